#include "svg_plot.hpp"

#include "navint/common/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace navint::tools {

namespace {

constexpr const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

std::string number(double v) {
    char buf[32];
    if (v != 0.0 && (std::abs(v) >= 1e6 || std::abs(v) < 1e-2)) {
        std::snprintf(buf, sizeof buf, "%.0e", v);
    } else {
        std::snprintf(buf, sizeof buf, "%g", v);
    }
    return buf;
}

/// Tick positions: decades on a log axis, 4–8 round steps on a linear one.
std::vector<double> ticks(double lo, double hi, bool log) {
    std::vector<double> out;
    if (log) {
        for (double d = std::pow(10.0, std::floor(std::log10(lo))); d <= hi * 1.0001; d *= 10.0) {
            if (d >= lo * 0.9999) out.push_back(d);
        }
        return out;
    }
    const double raw = (hi - lo) / 5.0;
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    double step = magnitude;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
        if (m * magnitude >= raw) {
            step = m * magnitude;
            break;
        }
    }
    for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) out.push_back(t);
    return out;
}

}  // namespace

std::string render_svg(const LinePlot& plot) {
    const double w = 680, h = 420, left = 70, right = 150, top = 34, bottom = 52;
    const double pw = w - left - right, ph = h - top - bottom;
    double x_lo = plot.x_lo, x_hi = plot.x_hi, y_lo = plot.y_lo, y_hi = plot.y_hi;
    if (x_lo >= x_hi || y_lo >= y_hi) {
        double xmin = std::numeric_limits<double>::max(), xmax = -xmin, ymin = xmin, ymax = -xmin;
        for (const auto& s : plot.series) {
            for (const auto& [x, y] : s.points) {
                xmin = std::min(xmin, x), xmax = std::max(xmax, x);
                ymin = std::min(ymin, y), ymax = std::max(ymax, y);
            }
        }
        for (const auto& [label, y] : plot.y_marks) ymin = std::min(ymin, y), ymax = std::max(ymax, y);
        if (x_lo >= x_hi) x_lo = xmin, x_hi = xmax;
        if (y_lo >= y_hi) {
            y_lo = plot.log_y ? std::pow(10.0, std::floor(std::log10(ymin))) : std::min(0.0, ymin);
            y_hi = plot.log_y ? std::pow(10.0, std::ceil(std::log10(ymax))) : ymax * 1.05;
        }
        if (!(x_lo < x_hi)) x_hi = x_lo + 1.0;
        if (!(y_lo < y_hi)) y_hi = y_lo + 1.0;
    }
    const auto fx = [&](double x) {
        const double u = plot.log_x ? (std::log10(x) - std::log10(x_lo)) / (std::log10(x_hi) - std::log10(x_lo))
                                    : (x - x_lo) / (x_hi - x_lo);
        return left + pw * u;
    };
    const auto fy = [&](double y) {
        const double u = plot.log_y ? (std::log10(y) - std::log10(y_lo)) / (std::log10(y_hi) - std::log10(y_lo))
                                    : (y - y_lo) / (y_hi - y_lo);
        return top + ph - ph * u;
    };
    std::ostringstream s;
    s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='" << left << "' y='20' font-size='14'>" << plot.title << "</text>\n";
    for (double t : ticks(y_lo, y_hi, plot.log_y)) {
        s << "<line x1='" << left << "' y1='" << fy(t) << "' x2='" << left + pw << "' y2='" << fy(t)
          << "' stroke='#ddd'/><text x='" << left - 8 << "' y='" << fy(t) + 4 << "' text-anchor='end'>" << number(t)
          << plot.tick_suffix << "</text>\n";
    }
    for (double t : ticks(x_lo, x_hi, plot.log_x)) {
        s << "<line x1='" << fx(t) << "' y1='" << top << "' x2='" << fx(t) << "' y2='" << top + ph
          << "' stroke='#eee'/><text x='" << fx(t) << "' y='" << top + ph + 18 << "' text-anchor='middle'>" << number(t)
          << plot.tick_suffix << "</text>\n";
    }
    for (const auto& [label, y] : plot.y_marks) {
        s << "<line x1='" << left << "' y1='" << fy(y) << "' x2='" << left + pw << "' y2='" << fy(y)
          << "' stroke='#888' stroke-dasharray='6 4'/><text x='" << left + pw - 4 << "' y='" << fy(y) - 4
          << "' text-anchor='end' fill='#555'>" << label << "</text>\n";
    }
    s << "<rect x='" << left << "' y='" << top << "' width='" << pw << "' height='" << ph
      << "' fill='none' stroke='#333'/>\n<text x='" << left + pw / 2 << "' y='" << h - 12 << "' text-anchor='middle'>"
      << plot.x_label << "</text>\n<text transform='translate(16," << top + ph / 2
      << ") rotate(-90)' text-anchor='middle'>" << plot.y_label << "</text>\n";
    for (std::size_t k = 0; k < plot.series.size(); ++k) {
        const auto& series = plot.series[k];
        const char* colour = kColours[k % std::size(kColours)];
        s << "<polyline fill='none' stroke-width='2' stroke='" << colour << "' points='";
        for (const auto& [x, y] : series.points) s << fx(x) << ',' << fy(y) << ' ';
        s << "'/>\n";
        if (series.points.size() <= 12) {
            for (const auto& [x, y] : series.points)
                s << "<circle cx='" << fx(x) << "' cy='" << fy(y) << "' r='3' fill='" << colour << "'/>\n";
        }
        s << "<text x='" << left + pw + 12 << "' y='" << top + 20 + 18 * static_cast<double>(k) << "' fill='" << colour
          << "'>" << series.name << "</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

void write_svg(const LinePlot& plot, const std::string& path) {
    std::ofstream out(path);
    if (!out) throw FileError(path, "", "cannot open for writing");
    out << render_svg(plot);
    if (!out) throw FileError(path, "", "write failed");
}

}  // namespace navint::tools
