// `navint spy`: what is on the wire, with no configuration — participants, topics (type, endpoints,
// measured rate and size, QoS and mismatches), echo as JSON lines, hz, bw and info. It sees any
// program's topics on the domain (same NAVINT_DOMAIN, or through ROS_DISCOVERY_SERVER as Fast DDS
// reads it): navint's types decode to JSON, other types show their name, endpoints, rate and size.

#include "commands.hpp"
#include "dds_cli.hpp"
#include "spy_filter.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/dds/sample_json.hpp"
#include "navint/dds/spy.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>

namespace navint::tools {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct SpyCli {
    ConnectionCli connection;
    double discovery_s = 2.0;
    double window_s = 3.0;
    bool json_out = false;
    std::vector<std::string> topics;
    bool once = false;
    std::uint64_t count = 0;
    std::string filter;
    std::string field;
    double timeout_s = 10.0;
    double renew_s = 30.0;
};

dds::ParticipantOptions spy_options(const SpyCli& c) { return participant_options(c.connection, "navint-spy"); }

std::unique_ptr<dds::Spy> make_spy(const SpyCli& c) { return std::make_unique<dds::Spy>(spy_options(c)); }

/// The spy's participant, started over when it finds no writer (RenewingSpy): nothing is subscribed
/// while it looks.
RenewingSpy spy_session(const SpyCli& c) { return RenewingSpy(spy_options(c), c.renew_s, "navint spy"); }

void sleep_for(double seconds) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < until && !app::shutdown_requested())
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

/// Every topic discovered, its endpoints, and its type: the writers' (else the readers').
struct TopicSummary {
    std::string type;
    std::vector<dds::DiscoveredEndpoint> writers, readers;
};
std::map<std::string, TopicSummary> summarize(const std::vector<dds::DiscoveredEndpoint>& endpoints) {
    std::map<std::string, TopicSummary> out;
    for (const auto& e : endpoints) {
        auto& t = out[e.topic];
        (e.writer ? t.writers : t.readers).push_back(e);
    }
    for (auto& [topic, t] : out) t.type = (t.writers.empty() ? t.readers : t.writers).front().type;
    return out;
}

/// Sample counts, sizes and arrival times of one topic.
struct Meter {
    std::atomic<std::size_t> historical{0};
    std::mutex mutex;
    std::vector<double> arrivals_s;
    std::vector<std::size_t> sizes;
    void add(std::size_t bytes, double t) {
        std::lock_guard lock(mutex);
        arrivals_s.push_back(t);
        sizes.push_back(bytes);
    }
};

struct Rates {
    std::size_t samples = 0;
    double rate_hz = 0.0;
    double min_gap_s = 0.0, max_gap_s = 0.0, std_gap_s = 0.0;
    double bytes_per_s = 0.0;
    double mean_bytes = 0.0;
    std::size_t min_bytes = 0, max_bytes = 0;
};

Rates rates(Meter& m, double window_s) {
    std::lock_guard lock(m.mutex);
    Rates r;
    r.samples = m.arrivals_s.size();
    if (r.samples == 0) return r;
    double total = 0;
    r.min_bytes = *std::min_element(m.sizes.begin(), m.sizes.end());
    r.max_bytes = *std::max_element(m.sizes.begin(), m.sizes.end());
    for (auto s : m.sizes) total += static_cast<double>(s);
    r.mean_bytes = total / static_cast<double>(r.samples);
    r.bytes_per_s = total / window_s;
    if (r.samples >= 2) {
        // The rate over the samples' own span: the first arrival may come late in the window.
        const double span = m.arrivals_s.back() - m.arrivals_s.front();
        r.rate_hz = span > 0 ? static_cast<double>(r.samples - 1) / span : 0.0;
        std::vector<double> gaps;
        for (std::size_t i = 1; i < r.samples; ++i) gaps.push_back(m.arrivals_s[i] - m.arrivals_s[i - 1]);
        r.min_gap_s = *std::min_element(gaps.begin(), gaps.end());
        r.max_gap_s = *std::max_element(gaps.begin(), gaps.end());
        double mean = 0, var = 0;
        for (double g : gaps) mean += g;
        mean /= static_cast<double>(gaps.size());
        for (double g : gaps) var += (g - mean) * (g - mean);
        r.std_gap_s = std::sqrt(var / static_cast<double>(gaps.size()));
    } else {
        r.rate_hz = static_cast<double>(r.samples) / window_s;
    }
    return r;
}

json qos_json(const dds::EndpointQosInfo& q) {
    return {{"reliability", q.reliable ? "reliable" : "best_effort"}, {"durability", q.durability}, {"keyed", q.keyed}};
}

std::map<std::string, std::string> participant_names(const dds::Spy& spy) {
    std::map<std::string, std::string> out;
    for (const auto& p : spy.participants()) out[p.guid_prefix] = p.name;
    return out;
}

json endpoint_json(const dds::DiscoveredEndpoint& e, const std::map<std::string, std::string>& names) {
    const auto it = names.find(e.participant);
    return {
        {"guid", e.guid}, {"participant", it == names.end() ? e.participant : it->second}, {"qos", qos_json(e.qos)}};
}

/// Listens to discovery for `discovery_s`, and on (up to `timeout_s`) until every pattern names a
/// topic with a writer: discovery takes longer on a loaded machine.
/// With none found, the spy starts over every `renew_s` (RenewingSpy).
void discover(RenewingSpy& spy, const std::vector<std::string>& patterns, double discovery_s, double timeout_s) {
    sleep_for(discovery_s);
    const auto until = Clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s - discovery_s));
    auto found = [&](const std::map<std::string, TopicSummary>& topics, const std::string& p) {
        return std::any_of(topics.begin(), topics.end(),
                           [&](const auto& t) { return !t.second.writers.empty() && topic_matches(p, t.first); });
    };
    while (Clock::now() < until && !app::shutdown_requested()) {
        const auto topics = summarize(spy->endpoints());
        const auto found_here = [&](const std::string& p) { return found(topics, p); };
        if (std::all_of(patterns.begin(), patterns.end(), found_here)) return;
        if (std::none_of(patterns.begin(), patterns.end(), found_here)) spy.renew_if_stalled(patterns.front());
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

/// Waits for discovery, then meters the chosen topics (all with writers when `patterns` is empty).
std::map<std::string, std::unique_ptr<Meter>> meter_topics(dds::Spy& spy, const std::vector<std::string>& patterns,
                                                           double window_s) {
    std::map<std::string, std::unique_ptr<Meter>> meters;
    const auto t0 = Clock::now();
    for (const auto& [topic, summary] : summarize(spy.endpoints())) {
        if (summary.writers.empty()) continue;
        if (!patterns.empty() && !matches_any(patterns, topic)) continue;
        auto meter = std::make_unique<Meter>();
        Meter* m = meter.get();
        spy.subscribe(topic, [m, t0](std::span<const std::uint8_t> cdr, const dds::Spy::SampleMeta& meta) {
            if (meta.historical) {
                ++m->historical;  // a transient local writer's history: no part of the rate
                return;
            }
            m->add(cdr.size(), std::chrono::duration<double>(Clock::now() - t0).count());
        });
        meters.emplace(topic, std::move(meter));
    }
    sleep_for(window_s);
    return meters;
}

/// "no writer of TOPIC on domain D", with whom the spy did meet and how many of their endpoints it
/// learnt: a participant missing from the list (a secured one it has not authenticated with), one
/// whose endpoints never came (secured: authenticated, its endpoint discovery stalled) and one that
/// has no such writer are told apart.
std::string no_writer(const RenewingSpy& spy, const std::string& topic, const std::string& within = "") {
    std::string met;
    std::size_t count = 0;
    const auto endpoints = spy->endpoints();
    for (const auto& p : spy->participants()) {
        const auto own = std::count_if(endpoints.begin(), endpoints.end(), [&](const dds::DiscoveredEndpoint& e) {
            return e.participant == p.guid_prefix;
        });
        met += (count++ == 0 ? "" : ", ") + (p.name.empty() ? p.guid_prefix : p.name) + " (" + std::to_string(own) +
               (own == 1 ? " endpoint)" : " endpoints)");
    }
    const std::string renewed = spy.renewals() == 0 ? ""
                                                    : ", having started over " + std::to_string(spy.renewals()) +
                                                          (spy.renewals() == 1 ? " time" : " times");
    return "no writer of " + topic + " on domain " + std::to_string(spy->domain_id()) + within + renewed +
           (count == 0 ? std::string(" (it met no participant)")
                       : " (it met " + std::to_string(count) + (count == 1 ? " participant: " : " participants: ") +
                             met + ")");
}

int run_participants(const SpyCli& c) {
    auto spy = make_spy(c);
    sleep_for(c.discovery_s);
    const auto parts = spy->participants();
    const auto endpoints = spy->endpoints();
    json out = json::array();
    for (const auto& p : parts) {
        int writers = 0, readers = 0;
        for (const auto& e : endpoints) {
            if (e.participant == p.guid_prefix) ++(e.writer ? writers : readers);
        }
        out.push_back({{"name", p.name}, {"guid_prefix", p.guid_prefix}, {"writers", writers}, {"readers", readers}});
    }
    if (c.json_out) {
        for (const auto& j : out) std::printf("%s\n", j.dump().c_str());
    } else {
        std::printf("%zu participants on domain %d\n", parts.size(), spy->domain_id());
        std::printf("%-28s %-36s %8s %8s\n", "name", "guid prefix", "writers", "readers");
        for (const auto& j : out)
            std::printf("%-28s %-36s %8d %8d\n", j["name"].get<std::string>().c_str(),
                        j["guid_prefix"].get<std::string>().c_str(), j["writers"].get<int>(), j["readers"].get<int>());
    }
    return 0;
}

int run_topics(const SpyCli& c, bool one_topic) {
    RenewingSpy spy = spy_session(c);
    discover(spy, c.topics, c.discovery_s, c.timeout_s);
    const auto meters = meter_topics(*spy, c.topics, c.window_s);
    const auto endpoints = spy->endpoints();
    const auto names = participant_names(*spy);
    const auto mismatches = dds::qos_mismatches(endpoints);
    const auto topics = summarize(endpoints);
    std::size_t shown = 0;
    for (const auto& [topic, s] : topics) {
        if (!c.topics.empty() && !matches_any(c.topics, topic)) continue;
        ++shown;
        Rates r;
        if (const auto m = meters.find(topic); m != meters.end()) r = rates(*m->second, c.window_s);
        json j{{"topic", topic},
               {"type", s.type},
               {"navint_type", dds::is_navint_type(s.type)},
               {"writers", s.writers.size()},
               {"readers", s.readers.size()},
               {"rate_hz", std::round(r.rate_hz * 100) / 100},
               {"samples", r.samples},
               {"mean_bytes", std::round(r.mean_bytes)},
               {"bytes_per_s", std::round(r.bytes_per_s)}};
        json ws = json::array(), rs = json::array(), problems = json::array();
        for (const auto& e : s.writers) ws.push_back(endpoint_json(e, names));
        for (const auto& e : s.readers) rs.push_back(endpoint_json(e, names));
        for (const auto& m : mismatches) {
            if (m.topic == topic)
                problems.push_back({{"writer", m.writer}, {"reader", m.reader}, {"problem", m.problem}});
        }
        j["writer_endpoints"] = ws;
        j["reader_endpoints"] = rs;
        j["mismatches"] = problems;
        if (c.json_out) {
            std::printf("%s\n", j.dump().c_str());
            continue;
        }
        if (one_topic) {
            std::printf("topic %s\n  type %s%s\n  %zu writers, %zu readers; %.2f samples/s, %.0f bytes each\n",
                        topic.c_str(), s.type.c_str(), dds::is_navint_type(s.type) ? " (navint: decoded by echo)" : "",
                        s.writers.size(), s.readers.size(), r.rate_hz, r.mean_bytes);
            for (const auto& [label, list] : {std::pair{"writer", &ws}, std::pair{"reader", &rs}}) {
                for (const auto& e : *list) {
                    std::printf("  %s %s of %s: %s, %s%s\n", label, e["guid"].get<std::string>().c_str(),
                                e["participant"].get<std::string>().c_str(),
                                e["qos"]["reliability"].get<std::string>().c_str(),
                                e["qos"]["durability"].get<std::string>().c_str(),
                                e["qos"]["keyed"].get<bool>() ? ", keyed" : "");
                }
            }
        } else {
            if (shown == 1) std::printf("%-34s %-32s %3s %3s %9s %9s\n", "topic", "type", "W", "R", "rate/s", "bytes");
            std::printf("%-34s %-32s %3zu %3zu %9.2f %9.0f\n", topic.c_str(), s.type.c_str(), s.writers.size(),
                        s.readers.size(), r.rate_hz, r.mean_bytes);
        }
        for (const auto& m : problems)
            std::printf("  QoS MISMATCH: %s (writer %s, reader %s)\n", m["problem"].get<std::string>().c_str(),
                        m["writer"].get<std::string>().c_str(), m["reader"].get<std::string>().c_str());
    }
    if (one_topic && shown == 0)
        throw ConfigError("no topic '" + c.topics.front() + "' on domain " + std::to_string(spy->domain_id()) +
                          " (after " + std::to_string(c.discovery_s) + " s of discovery)");
    if (!c.json_out && !one_topic) std::printf("%zu topics on domain %d\n", shown, spy->domain_id());
    return 0;
}

int run_rates(const SpyCli& c, bool bandwidth) {
    RenewingSpy spy = spy_session(c);
    discover(spy, c.topics, c.discovery_s, c.timeout_s);
    const auto meters = meter_topics(*spy, c.topics, c.window_s);
    if (meters.empty()) throw ConfigError(no_writer(spy, c.topics.front()));
    for (const auto& [topic, meter] : meters) {
        const Rates r = rates(*meter, c.window_s);
        if (c.json_out) {
            std::printf("%s\n", json{{"topic", topic},
                                     {"samples", r.samples},
                                     {"window_s", c.window_s},
                                     {"rate_hz", r.rate_hz},
                                     {"min_gap_s", r.min_gap_s},
                                     {"max_gap_s", r.max_gap_s},
                                     {"std_gap_s", r.std_gap_s},
                                     {"bytes_per_s", r.bytes_per_s},
                                     {"mean_bytes", r.mean_bytes},
                                     {"min_bytes", r.min_bytes},
                                     {"max_bytes", r.max_bytes}}
                                    .dump()
                                    .c_str());
        } else if (bandwidth) {
            std::printf("%-34s %10.1f kB/s  mean %.0f B  min %zu B  max %zu B  (%zu samples in %.1f s)\n",
                        topic.c_str(), r.bytes_per_s / 1000.0, r.mean_bytes, r.min_bytes, r.max_bytes, r.samples,
                        c.window_s);
        } else {
            std::printf("%-34s %9.2f Hz  gaps min %.4f s max %.4f s std %.4f s  (%zu samples in %.1f s)\n",
                        topic.c_str(), r.rate_hz, r.min_gap_s, r.max_gap_s, r.std_gap_s, r.samples, c.window_s);
        }
    }
    return 0;
}

int run_echo(const SpyCli& c) {
    const SpyFilter filter = SpyFilter::parse(c.filter);
    const SpyPath field = SpyPath::parse(c.field);
    RenewingSpy spy = spy_session(c);
    // Subscribe to every matching topic as its writers appear, until the timeout finds none.
    std::mutex out_mutex;
    std::atomic<std::uint64_t> printed{0};
    std::set<std::string> subscribed, done;
    const auto started = Clock::now();
    auto print = [&](const std::string& topic, const std::string& type, std::span<const std::uint8_t> cdr) {
        json line{{"topic", topic}, {"type", type}};
        std::optional<json> sample = dds::decode_json(type, cdr);
        if (sample) {
            if (!filter.accepts(*sample)) return;
            line["sample"] = field.empty() ? *sample : field.select(*sample);
        } else {
            if (!c.filter.empty()) return;  // nothing to filter on
            line["bytes"] = cdr.size();
        }
        std::lock_guard lock(out_mutex);
        if (c.once && done.count(topic)) return;
        if (c.count > 0 && printed >= c.count) return;
        if (c.json_out || !field.empty()) {
            std::printf("%s\n", (field.empty() ? line : line["sample"]).dump().c_str());
        } else {
            std::printf("%s %s\n", topic.c_str(),
                        (sample ? line["sample"] : json{{"bytes", cdr.size()}}).dump().c_str());
        }
        std::fflush(stdout);
        ++printed;
        if (c.once) done.insert(topic);
    };
    while (!app::shutdown_requested()) {
        for (const auto& [topic, s] : summarize(spy->endpoints())) {
            if (s.writers.empty() || subscribed.count(topic) || !matches_any(c.topics, topic)) continue;
            const std::string type = s.writers.front().type;
            spy->subscribe(topic, [&print, topic, type](std::span<const std::uint8_t> cdr,
                                                        const dds::Spy::SampleMeta&) { print(topic, type, cdr); });
            subscribed.insert(topic);
        }
        const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
        {
            std::lock_guard lock(out_mutex);
            if (c.count > 0 && printed >= c.count) break;
            if (c.once && !subscribed.empty() && done.size() == subscribed.size() && elapsed > c.discovery_s) break;
        }
        if (subscribed.empty()) spy.renew_if_stalled(c.topics.front());
        if (subscribed.empty() && elapsed > c.timeout_s) {
            throw ConfigError(
                no_writer(spy, c.topics.front(), " within " + std::to_string(static_cast<int>(c.timeout_s)) + " s"));
        }
        if (c.window_s > 0 && !c.once && c.count == 0 && elapsed > c.window_s) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
}

void connection_options(CLI::App* cmd, SpyCli& c) {
    add_connection_options(cmd, c.connection);
    cmd->add_option("--discovery", c.discovery_s, "seconds to listen to discovery first")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_flag("--json", c.json_out, "JSON lines");
    cmd->add_option("--timeout", c.timeout_s, "seconds to wait for the topics asked for to appear")
        ->capture_default_str();
}

/// Where the spy waits for writers of the topics asked for.
void renew_option(CLI::App* cmd, SpyCli& c) { add_renew_option(cmd, c.renew_s, "the topics asked for"); }

}  // namespace

void add_spy_commands(CLI::App& app) {
    auto* spy = app.add_subcommand("spy", "what is on the wire: participants, topics, echo, hz, bw, info");
    spy->require_subcommand(1);
    auto guard = [](const char* name, auto fn) {
        return [name, fn] {
            command_result() = app::guarded_main(name, [&] {
                logging::setup("warn");
                app::install_signal_handlers();
                return fn();
            });
        };
    };

    auto p = std::make_shared<SpyCli>();
    auto* participants = spy->add_subcommand("participants", "the participants on the domain, with their endpoints");
    connection_options(participants, *p);
    participants->callback(guard("navint spy participants", [p] { return run_participants(*p); }));

    auto t = std::make_shared<SpyCli>();
    auto* topics =
        spy->add_subcommand("topics", "every topic: type, writers and readers, measured rate and size, QoS mismatches");
    connection_options(topics, *t);
    renew_option(topics, *t);
    topics->add_option("--window", t->window_s, "seconds to measure rates")->capture_default_str();
    topics->add_option("patterns", t->topics, "topic names or wildcards (default: all)");
    topics->callback(guard("navint spy topics", [t] { return run_topics(*t, false); }));

    auto i = std::make_shared<SpyCli>();
    auto* info = spy->add_subcommand("info", "one topic: its type, every writer and reader with its QoS, mismatches");
    connection_options(info, *i);
    renew_option(info, *i);
    info->add_option("--window", i->window_s, "seconds to measure the rate")->capture_default_str();
    info->add_option("topic", i->topics, "topic name")->required()->expected(1);
    info->callback(guard("navint spy info", [i] { return run_topics(*i, true); }));

    auto e = std::make_shared<SpyCli>();
    e->window_s = 0.0;
    auto* echo = spy->add_subcommand("echo", "print a topic's samples (navint's types as JSON) until Ctrl-C");
    connection_options(echo, *e);
    renew_option(echo, *e);
    echo->add_option("topics", e->topics, "topic names or wildcards, e.g. 'navint/intent/*'")->required();
    echo->add_flag("--once", e->once, "one sample of each matching topic, then exit");
    echo->add_option("--count", e->count, "exit after this many samples");
    echo->add_option("--seconds", e->window_s, "exit after this many seconds");
    echo->add_option("--filter", e->filter,
                     "only samples where PATH OP VALUE holds, e.g. 'agents.*.speed_mps>5' or 'kind==hiding' "
                     "(OP: == != < <= > >=; * matches any array element)");
    echo->add_option("--field", e->field, "print only this field, e.g. 'sim_time_s' or 'pairs.0.intention'");
    echo->callback(guard("navint spy echo", [e] { return run_echo(*e); }));

    auto h = std::make_shared<SpyCli>();
    h->window_s = 5.0;
    auto* hz = spy->add_subcommand("hz", "samples per second of topics over a window");
    connection_options(hz, *h);
    renew_option(hz, *h);
    hz->add_option("topics", h->topics, "topic names or wildcards")->required();
    hz->add_option("--window", h->window_s, "seconds to measure")->check(navint::cli::positive)->capture_default_str();
    hz->callback(guard("navint spy hz", [h] { return run_rates(*h, false); }));

    auto b = std::make_shared<SpyCli>();
    b->window_s = 5.0;
    auto* bw = spy->add_subcommand("bw", "bytes per second of topics over a window");
    connection_options(bw, *b);
    renew_option(bw, *b);
    bw->add_option("topics", b->topics, "topic names or wildcards")->required();
    bw->add_option("--window", b->window_s, "seconds to measure")->check(navint::cli::positive)->capture_default_str();
    bw->callback(guard("navint spy bw", [b] { return run_rates(*b, true); }));
}

}  // namespace navint::tools
