#include "report.hpp"

#include "navint/common/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace navint::tools {

namespace {

const char* intention_colour(Intention i) {
    switch (i) {
        case Intention::approach:
            return "#e0443c";
        case Intention::intercept:
            return "#c23bd4";
        case Intention::pass:
            return "#3b8fd9";
        case Intention::overtake:
            return "#e3a21a";
        case Intention::follow:
            return "#2f9e44";
        case Intention::hide:
            return "#555555";
        default:
            return "#999999";
    }
}

const char* class_colour(AgentClass c) {
    switch (c) {
        case AgentClass::navy:
            return "#44aaff";
        case AgentClass::merchant:
            return "#cccccc";
        case AgentClass::tanker:
            return "#bb9966";
        case AgentClass::passenger:
            return "#88ee88";
        case AgentClass::fishing:
            return "#dddd66";
        case AgentClass::small_boat:
            return "#ff6666";
        case AgentClass::tug:
            return "#cc88ff";
        case AgentClass::pleasure:
            return "#66dddd";
        default:
            return "#999999";
    }
}

std::string legend_svg(double x, double y, const std::vector<Intention>& intentions) {
    std::string out;
    for (const Intention i : intentions) {
        out += fmt::format(
            "<rect x=\"{}\" y=\"{}\" width=\"12\" height=\"10\" fill=\"{}\"/><text x=\"{}\" y=\"{}\">{}</text>", x,
            y - 9, intention_colour(i), x + 15, y, to_string(i));
        x += 90;
    }
    return out;
}

}  // namespace

void HtmlReport::heading(const std::string& text) { body_ += "<h2>" + escape(text) + "</h2>\n"; }
void HtmlReport::paragraph(const std::string& text) { body_ += "<p>" + escape(text) + "</p>\n"; }

void HtmlReport::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    body_ += "<table><tr>";
    for (const auto& h : header) body_ += "<th>" + escape(h) + "</th>";
    body_ += "</tr>\n";
    for (const auto& r : rows) {
        body_ += "<tr>";
        for (const auto& c : r) body_ += "<td>" + escape(c) + "</td>";
        body_ += "</tr>\n";
    }
    body_ += "</table>\n";
}

void HtmlReport::figures(const std::vector<std::pair<std::string, std::string>>& caption_and_svg) {
    body_ += "<div class=\"grid\">";
    for (const auto& [caption, svg] : caption_and_svg)
        body_ += "<figure>" + svg + "<figcaption>" + escape(caption) + "</figcaption></figure>";
    body_ += "</div>\n";
}

void HtmlReport::svg(const std::string& svg) { body_ += "<div class=\"fig\">" + svg + "</div>\n"; }

void HtmlReport::write(const std::string& path) const {
    std::ofstream out(path);
    if (!out) throw FileError(path, "", "cannot open for writing");
    out << "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(title_)
        << "</title><style>body{font:14px system-ui,sans-serif;margin:24px;max-width:1200px}"
           "table{border-collapse:collapse;margin:8px 0}td,th{border:1px solid #ccc;padding:3px "
           "8px;text-align:right}th{background:#eef}td:first-child{text-align:left}.fig{margin:12px 0}"
           ".grid{display:flex;flex-wrap:wrap;gap:12px}figure{margin:0}figcaption{font-size:12px;color:#444}"
           "</style></head><body><h1>"
        << escape(title_) << "</h1>\n"
        << body_ << "</body></html>\n";
    if (!out) throw FileError(path, "", "write failed");
}

std::string HtmlReport::escape(const std::string& s) {
    std::string o;
    for (char ch : s) o += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : std::string(1, ch);
    return o;
}

std::string fixed(double v, int digits) { return fmt::format("{:.{}f}", v, digits); }

std::string agent_label(const Scenario& scenario, std::uint32_t id) {
    const AgentSpec* a = scenario.find_agent(id);
    return a != nullptr && !a->name.empty() ? a->name + " (" + std::to_string(id) + ")" : std::to_string(id);
}

const std::map<Intention, std::array<double, 3>>& thesis_lowlevel() {
    static const std::map<Intention, std::array<double, 3>> t{{Intention::approach, {100, 8.95, 90.9}},
                                                              {Intention::pass, {100, 68.0, 96.5}},
                                                              {Intention::overtake, {100, 56.8, 64.6}},
                                                              {Intention::follow, {100, 1.92, 99.3}},
                                                              {Intention::intercept, {100, 11.3, 88.8}}};
    return t;
}

const std::map<std::string, double>& thesis_complex() {
    static const std::map<std::string, double> t{
        {"hormuz", 1.50}, {"san_diego", 2.31}, {"hide", 3.03}, {"blockade", 0.0}, {"hammer_and_anvil", 5.04}};
    return t;
}

const std::vector<ThesisPlan>& thesis_plans() {
    static const std::vector<ThesisPlan> t{
        {"blockade", "blockade", "blockade", 3.12},
        {"blockade_in_hammer_and_anvil", "hammer_and_anvil", "hammer_and_anvil/blockade", 3.10},
        {"hammer_and_anvil", "hammer_and_anvil", "hammer_and_anvil", 5.23}};
    return t;
}

std::vector<TimelineRow> pair_timelines(const Scenario& scenario, const std::vector<PipelineStep>& steps,
                                        const std::vector<std::pair<std::uint32_t, std::uint32_t>>& extra) {
    const auto name = [&](std::uint32_t id) { return agent_label(scenario, id); };
    // The recognized spans of one ordered pair (or, for hiding, of the ship hiding from the vessel).
    const auto spans = [&](std::uint32_t actor, std::uint32_t target, bool hiding) {
        std::vector<TimelineSpan> out;
        for (std::size_t k = 0; k < steps.size(); ++k) {
            std::optional<Intention> now;
            if (hiding) {
                if (steps[k].hiding.count({target, actor}) != 0) now = Intention::hide;
            } else {
                for (const planner::Recognized& r : steps[k].recognized) {
                    if (r.actor == actor && r.target == target) now = r.intention;
                }
            }
            const double t0 = steps[k].time_s;
            const double t1 = k + 1 < steps.size() ? steps[k + 1].time_s : t0;
            if (!now) continue;
            if (!out.empty() && out.back().intention == *now && out.back().end_s == t0) {
                out.back().end_s = t1;
            } else {
                out.push_back({t0, t1, *now});
            }
        }
        return out;
    };
    std::vector<TimelineRow> rows;
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> row_of;  // low-level pairs
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> hide_row_of;
    for (const TruthLabel& l : scenario.truth) {
        if (l.target == 0) continue;
        const bool hiding = l.intention == Intention::hide;
        auto& index = hiding ? hide_row_of : row_of;
        const auto key = std::pair(l.actor, l.target);
        auto it = index.find(key);
        if (it == index.end()) {
            it = index.emplace(key, rows.size()).first;
            rows.push_back({name(l.actor) + (hiding ? " hides from " : " → ") + name(l.target),
                            {},
                            spans(l.actor, l.target, hiding)});
        }
        rows[it->second].truth.push_back({l.start_s, l.end_s.value_or(scenario.duration_s), l.intention});
    }
    for (const auto& key : extra) {
        if (row_of.count(key)) continue;
        row_of.emplace(key, rows.size());
        rows.push_back({name(key.first) + " → " + name(key.second), {}, spans(key.first, key.second, false)});
    }
    return rows;
}

std::string timeline_svg(const std::vector<TimelineRow>& rows, double duration_s) {
    const double w = 1100, left = 260, row = 22, top = 22;
    const double h = top + 30 + row * static_cast<double>(rows.size());
    const double T = duration_s > 0 ? duration_s : 1.0;
    auto X = [&](double t) { return left + (w - left - 10) * std::clamp(t, 0.0, T) / T; };
    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" "
        "font-family=\"sans-serif\" font-size=\"11\">",
        w, h);
    out += legend_svg(left, 12,
                      {Intention::approach, Intention::pass, Intention::overtake, Intention::follow,
                       Intention::intercept, Intention::hide});
    out += fmt::format("<text x=\"{}\" y=\"12\">outline: truth, fill: recognized</text>", left + 560);
    for (int k = 0; k <= 10; ++k) {
        const double t = T * k / 10.0;
        out += fmt::format(
            "<line x1=\"{0}\" x2=\"{0}\" y1=\"{4}\" y2=\"{1}\" stroke=\"#eee\"/>"
            "<text x=\"{0}\" y=\"{2}\" text-anchor=\"middle\">{3:.0f} s</text>",
            X(t), h - 18, h - 4, t, top);
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const double y = top + 4 + row * static_cast<double>(i);
        out += fmt::format("<text x=\"4\" y=\"{}\">{}</text>", y + 12, HtmlReport::escape(rows[i].title));
        for (const TimelineSpan& s : rows[i].recognized) {
            out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"12\" fill=\"{}\" opacity=\"0.8\"/>",
                               X(s.start_s), y + 2, std::max(0.5, X(s.end_s) - X(s.start_s)),
                               intention_colour(s.intention));
        }
        for (const TimelineSpan& s : rows[i].truth) {
            out += fmt::format(
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"16\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>",
                X(s.start_s), y, std::max(1.0, X(s.end_s) - X(s.start_s)), intention_colour(s.intention));
        }
    }
    return out + "</svg>";
}

LinePlot activation_plot(const std::string& scenario_name, const std::vector<PipelineStep>& steps,
                         const planner::NetworkSet& networks, const std::string& network, std::uint32_t vessel) {
    LinePlot plot;
    plot.title = scenario_name + ": " + network + " network and threat level, vessel " + std::to_string(vessel);
    plot.x_label = "simulation time (s)";
    plot.y_label = "activation";
    std::map<std::string, PlotSeries> series;
    for (const PipelineStep& step : steps) {
        for (const planner::NodeLevel& n : step.planner.nodes) {
            if (n.target != vessel) continue;
            const bool mine = n.node.rfind(network + "/", 0) == 0;
            const bool threat = n.node == "threat/threat";
            if (!mine && !threat) continue;
            auto& ser = series[n.node];
            ser.name = threat ? "threat level" : n.node.substr(network.size() + 1);
            ser.points.emplace_back(step.time_s, n.activation);
        }
    }
    for (auto& [name, ser] : series) plot.series.push_back(std::move(ser));
    for (const planner::NetworkSpec& spec : networks.plans) {
        if (spec.name != network) continue;
        for (const planner::NodeSpec& node : spec.nodes) {
            if (!node.detect_threshold) continue;
            const auto same = std::find_if(plot.y_marks.begin(), plot.y_marks.end(),
                                           [&](const auto& m) { return m.second == *node.detect_threshold; });
            if (same == plot.y_marks.end()) {
                plot.y_marks.emplace_back(node.id + " detected", *node.detect_threshold);
            } else {
                same->first = "plans detected";
            }
        }
    }
    return plot;
}

std::string map_svg(const Scenario& scenario, const MapMoment& m) {
    const double x0 = scenario.bounds_min.x_m, y0 = scenario.bounds_min.y_m;
    const double span_x = std::max(1.0, scenario.bounds_max.x_m - x0),
                 span_y = std::max(1.0, scenario.bounds_max.y_m - y0);
    const double scale = std::min(540.0 / span_x, 540.0 / span_y);
    const double w = span_x * scale, h = span_y * scale;
    auto X = [&](double x) { return (x - x0) * scale; };
    auto Y = [&](double y) { return h - (y - y0) * scale; };
    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" font-family=\"sans-serif\" "
        "font-size=\"11\"><rect width=\"100%\" height=\"100%\" fill=\"#0b1d2a\"/>",
        w, h);
    for (const LandMass& land : scenario.land) {
        out += "<polygon fill=\"#3b4a3a\" stroke=\"#6b7a5a\" points=\"";
        for (const Vec2& p : land.outline) out += fmt::format("{:.1f},{:.1f} ", X(p.x_m), Y(p.y_m));
        out += "\"/>";
    }
    std::map<std::uint32_t, const MapShip*> at;
    for (const MapShip& s : m.ships) at[s.id] = &s;
    const auto is_navy = [&](std::uint32_t id) {
        const AgentSpec* a = scenario.find_agent(id);
        return a != nullptr && a->agent_class == AgentClass::navy;
    };
    for (const planner::Recognized& r : m.intentions) {
        const auto a = at.find(r.actor), t = at.find(r.target);
        if (a == at.end() || t == at.end()) continue;
        const bool hostile =
            is_navy(r.target) && (r.intention == Intention::approach || r.intention == Intention::intercept);
        out += fmt::format(
            "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{}\" "
            "opacity=\"0.85\"/>",
            X(a->second->x_m), Y(a->second->y_m), X(t->second->x_m), Y(t->second->y_m), intention_colour(r.intention),
            hostile ? 2.5 : 1.2);
    }
    for (const auto& [vessel, ship] : m.hiding) {
        const auto s = at.find(ship);
        if (s == at.end()) continue;
        out += fmt::format(
            "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9\" fill=\"none\" stroke=\"#aaa\" stroke-dasharray=\"3 2\"/>",
            X(s->second->x_m), Y(s->second->y_m));
    }
    for (const MapShip& s : m.ships) {
        const AgentSpec* spec = scenario.find_agent(s.id);
        const AgentClass cls = spec != nullptr ? spec->agent_class : AgentClass::unknown;
        const double r = cls == AgentClass::navy ? 8.0 : 5.0;
        const double dx = std::sin(s.heading_rad), dy = -std::cos(s.heading_rad);  // screen y grows down
        const double cx = X(s.x_m), cy = Y(s.y_m);
        out += fmt::format(
            "<polygon fill=\"{}\" points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\"><title>{} "
            "({})</title></polygon>",
            class_colour(cls), cx + dx * r, cy + dy * r, cx - dx * r * 0.6 - dy * r * 0.5,
            cy - dy * r * 0.6 + dx * r * 0.5, cx - dx * r * 0.6 + dy * r * 0.5, cy - dy * r * 0.6 - dx * r * 0.5,
            HtmlReport::escape(spec != nullptr ? spec->name : ""), s.id);
        if (cls == AgentClass::navy) {
            std::string text = HtmlReport::escape(spec->name);
            for (const planner::ThreatLevel& t : m.threats) {
                if (t.vessel == s.id) text += fmt::format(" · threat {:.1f}", t.level);
            }
            out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#cde\">{}</text>", cx + 10, cy - 8, text);
        }
    }
    double plan_y = 16;
    for (const planner::PlanDetection& p : m.plans) {
        const auto v = at.find(p.target);
        if (v != at.end()) {
            out += fmt::format(
                "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"16\" fill=\"none\" stroke=\"#ffcc55\" stroke-width=\"2\"/>",
                X(v->second->x_m), Y(v->second->y_m));
        }
        std::string members;
        for (const std::uint32_t id : p.members) members += (members.empty() ? "" : ", ") + std::to_string(id);
        out += fmt::format("<text x=\"6\" y=\"{:.0f}\" fill=\"#ffcc55\" font-weight=\"bold\">{} against {} ({})</text>",
                           plan_y, HtmlReport::escape(p.plan), p.target, members);
        plan_y += 14;
    }
    out += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" fill=\"#cde\" text-anchor=\"end\">t = {:.0f} s</text>", w - 6,
                       h - 6, m.time_s);
    return out + "</svg>";
}

}  // namespace navint::tools
