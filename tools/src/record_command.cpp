// `navint record`, `navint replay` and `navint mcap info|cat`: DDS traffic kept in MCAP files (raw
// CDR payloads, `cdr` message encoding; each navint channel's schema its self-contained OMG IDL, so
// Foxglove decodes them) and put back on the wire with the original timing or faster, so the
// recognizers can be re-run on recorded traffic.

#include "commands.hpp"
#include "dds_cli.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/mcap.hpp"
#include "navint/dds/sample_json.hpp"
#include "navint/dds/spy.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

namespace navint::tools {

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t now_ns() {
    return static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
            .count());
}

struct RecordCli {
    ConnectionCli connection;
    std::string out = "navint.mcap";
    std::vector<std::string> topics{"navint/*"};
    std::optional<double> duration_s;
    double renew_s = 30.0;
};

int run_record(const RecordCli& c) {
    logging::setup("warn");
    app::install_signal_handlers();
    // Started over while it has subscribed to nothing and found no writer (RenewingSpy).
    RenewingSpy spy(participant_options(c.connection, "navint-record"), c.renew_s, "navint record");
    mcap::Writer writer(c.out);
    std::mutex mutex;
    std::map<std::string, std::uint64_t> counts;
    std::set<std::string> subscribed;
    bool closed = false;                           // under mutex: no more writes
    std::string failure;                           // under mutex: a write that failed
    std::map<std::string, std::uint16_t> schemas;  // by type name
    const auto started = Clock::now();
    app::StatusLine status(stderr, std::chrono::seconds(1));
    while (!app::shutdown_requested()) {
        for (const auto& e : spy->endpoints()) {
            if (!e.writer || subscribed.count(e.topic) || !matches_any(c.topics, e.topic)) continue;
            std::uint16_t schema_id = 0;
            {
                std::lock_guard lock(mutex);
                if (const auto s = schemas.find(e.type); s != schemas.end()) {
                    schema_id = s->second;
                } else if (const std::string idl = dds::idl_schema(e.type); !idl.empty()) {
                    schema_id = schemas[e.type] = writer.add_schema(e.type, "omgidl", idl);
                }
            }
            std::uint16_t channel = 0;
            {
                std::lock_guard lock(mutex);
                std::map<std::string, std::string> metadata{
                    {"dds_type", e.type},
                    {"reliability", e.qos.reliable ? "reliable" : "best_effort"},
                    {"durability", e.qos.durability},
                    {"keyed", e.qos.keyed ? "true" : "false"}};
                if (e.qos.deadline_s > 0) metadata["deadline_s"] = fmt::format("{}", e.qos.deadline_s);
                channel = writer.add_channel(schema_id, e.topic, "cdr", metadata);
            }
            const std::string topic = e.topic;
            spy->subscribe(topic,
                           [&, channel, topic](std::span<const std::uint8_t> cdr, const dds::Spy::SampleMeta& m) {
                               std::lock_guard lock(mutex);
                               if (closed) return;  // samples still arriving while the spy shuts down
                               try {
                                   writer.write(channel, now_ns(), m.source_time_ns, cdr);
                                   ++counts[topic];
                               } catch (const std::exception& error) {
                                   failure = error.what();  // reported on the main thread; never thrown on Fast DDS's
                                   closed = true;
                               }
                           });
            subscribed.insert(topic);
            status.print_above("recording " + topic + " (" + e.type + ")");
        }
        if (subscribed.empty()) spy.renew_if_stalled(c.topics.front());
        const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
        if (c.duration_s && elapsed >= *c.duration_s) break;
        {
            std::lock_guard lock(mutex);
            if (!failure.empty()) break;
            status.update(
                fmt::format("recording {} topics, {} messages to {}", subscribed.size(), writer.messages(), c.out),
                c.duration_s ? std::optional(elapsed / *c.duration_s) : std::nullopt);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    status.finish();
    std::lock_guard lock(mutex);
    closed = true;
    if (!failure.empty()) throw Error("navint record: " + failure);
    writer.close();
    std::printf("wrote %s: %llu messages on %zu topics\n", c.out.c_str(),
                static_cast<unsigned long long>(writer.messages()), subscribed.size());
    for (const auto& [topic, n] : counts)
        std::printf("  %-34s %llu\n", topic.c_str(), static_cast<unsigned long long>(n));
    return 0;
}

struct ReplayCli {
    ConnectionCli connection;
    std::string file;
    double rate = 1.0;
    std::vector<std::string> topics{"*"};
    double wait_s = 3.0;
    std::size_t readers = 0;
};

int run_replay(const ReplayCli& c) {
    logging::setup("warn");
    app::install_signal_handlers();
    const mcap::Contents file = mcap::read(c.file);
    auto options = participant_options(c.connection, "navint-replay");
    options.security_role = "run";  // it writes every topic it replays, as navint run does
    dds::Spy spy(options);
    std::map<std::uint16_t, std::unique_ptr<dds::Spy::RawWriter>> writers;
    for (const auto& [id, ch] : file.channels) {
        if (!matches_any(c.topics, ch.topic)) continue;
        if (ch.message_encoding != "cdr")
            throw FileError(c.file, "channel " + std::to_string(id),
                            "message encoding '" + ch.message_encoding + "' (navint replays cdr only)");
        const auto meta = [&](const std::string& k, const std::string& fallback) {
            const auto it = ch.metadata.find(k);
            return it == ch.metadata.end() ? fallback : it->second;
        };
        const std::string type = recorded_type(file, ch);
        if (type.empty()) throw FileError(c.file, "channel " + std::to_string(id), "no DDS type name for " + ch.topic);
        dds::EndpointQosInfo qos;
        qos.reliable = meta("reliability", "reliable") == "reliable";
        qos.durability = meta("durability", "volatile");
        qos.keyed = meta("keyed", "false") == "true";
        qos.deadline_s = recorded_deadline_s(c.file, ch);
        writers[id] = spy.advertise(ch.topic, type, qos);
    }
    if (writers.empty()) throw ConfigError(c.file + ": no channel matches the topics asked for");
    // Give readers the chance to match so the first samples are not lost.
    const auto until = Clock::now() + std::chrono::duration<double>(c.wait_s);
    while (Clock::now() < until && !app::shutdown_requested()) {
        const bool all = std::all_of(writers.begin(), writers.end(), [&](const auto& w) {
            return w.second->matched() >= std::max<std::size_t>(c.readers, 1);
        });
        if (all) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const auto order = in_log_order(file, [&](const mcap::Channel& ch) { return writers.count(ch.id) != 0; });
    if (order.empty()) throw ConfigError(c.file + ": no messages on the chosen topics");
    const std::uint64_t first = order.front()->log_time_ns;
    const auto start = Clock::now();
    std::uint64_t sent = 0;
    app::StatusLine status(stderr, std::chrono::seconds(1));
    const double span_s = static_cast<double>(order.back()->log_time_ns - first) * 1e-9;
    for (const mcap::Message* m : order) {
        if (app::shutdown_requested()) break;
        if (c.rate > 0.0) {
            const double at_s = static_cast<double>(m->log_time_ns - first) * 1e-9 / c.rate;
            std::this_thread::sleep_until(
                start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(at_s)));
            status.update(
                fmt::format("replaying {}: {} of {} messages", c.file, sent, order.size()),
                span_s > 0 ? std::optional(static_cast<double>(m->log_time_ns - first) * 1e-9 / span_s) : std::nullopt);
        }
        writers.at(m->channel_id)->write(m->data);
        ++sent;
    }
    status.finish();
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let reliable samples reach their readers
    std::printf("replayed %llu messages on %zu topics from %s\n", static_cast<unsigned long long>(sent), writers.size(),
                c.file.c_str());
    return 0;
}

int run_mcap_info(const std::string& path) {
    const mcap::Contents f = mcap::read(path);
    std::map<std::uint16_t, std::uint64_t> counts;
    std::uint64_t lo = UINT64_MAX, hi = 0;
    for (const auto& m : f.messages) {
        ++counts[m.channel_id];
        lo = std::min(lo, m.log_time_ns);
        hi = std::max(hi, m.log_time_ns);
    }
    std::printf("%s: library '%s', %zu messages on %zu channels over %.2f s\n", path.c_str(), f.library.c_str(),
                f.messages.size(), f.channels.size(), f.messages.empty() ? 0.0 : static_cast<double>(hi - lo) * 1e-9);
    for (const auto& [id, ch] : f.channels) {
        const std::string schema =
            ch.schema_id ? f.schemas.at(ch.schema_id).name + " (" + f.schemas.at(ch.schema_id).encoding + ")"
                         : "no schema";
        std::printf("  %-34s %8llu  %s, %s\n", ch.topic.c_str(), static_cast<unsigned long long>(counts[id]),
                    ch.message_encoding.c_str(), schema.c_str());
    }
    return 0;
}

int run_mcap_cat(const std::string& path, const std::vector<std::string>& topics) {
    const mcap::Contents f = mcap::read(path);
    for (const auto& m : f.messages) {
        const auto& ch = f.channels.at(m.channel_id);
        if (!topics.empty() && !matches_any(topics, ch.topic)) continue;
        const std::string type = recorded_type(f, ch);
        nlohmann::json line{{"topic", ch.topic}, {"log_time_ns", m.log_time_ns}};
        if (auto j = dds::decode_json(type, m.data)) {
            line["sample"] = std::move(*j);
        } else {
            line["bytes"] = m.data.size();
        }
        std::printf("%s\n", line.dump().c_str());
    }
    return 0;
}

}  // namespace

void add_record_commands(CLI::App& app) {
    auto r = std::make_shared<RecordCli>();
    auto* record = app.add_subcommand("record", "record DDS topics into an MCAP file until Ctrl-C (or --duration)");
    add_connection_options(record, r->connection);
    record->add_option("-o,--out", r->out, "MCAP file to write")->capture_default_str();
    record->add_option("topics", r->topics, "topic names or wildcards (default: navint/*)");
    record->add_option("--duration", r->duration_s, "seconds to record")->check(navint::cli::positive);
    add_renew_option(record, r->renew_s, "the topics asked for while it records none");
    record->callback([r] { command_result() = app::guarded_main("navint record", [&] { return run_record(*r); }); });

    auto p = std::make_shared<ReplayCli>();
    auto* replay = app.add_subcommand("replay", "publish an MCAP recording again, with its timing or faster");
    add_connection_options(replay, p->connection);
    replay->add_option("file", p->file, "MCAP file")->required()->check(CLI::ExistingFile);
    replay->add_option("--rate", p->rate, "speed: 1 the original timing, 10 ten times faster, 0 as fast as possible")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    replay->add_option("--topics", p->topics, "only these topics (names or wildcards)");
    replay->add_option("--wait", p->wait_s, "seconds to wait for readers to match before the first message")
        ->capture_default_str();
    replay->add_option("--readers", p->readers, "wait (up to --wait) until each topic has this many readers");
    replay->callback([p] { command_result() = app::guarded_main("navint replay", [&] { return run_replay(*p); }); });

    auto* mcap_cmd = app.add_subcommand("mcap", "look inside MCAP recordings");
    mcap_cmd->require_subcommand(1);
    auto info_file = std::make_shared<std::string>();
    auto* info = mcap_cmd->add_subcommand("info", "channels, schemas, message counts and time span");
    info->add_option("file", *info_file, "MCAP file")->required();
    info->callback([info_file] {
        command_result() = app::guarded_main("navint mcap info", [&] { return run_mcap_info(*info_file); });
    });
    auto cat_file = std::make_shared<std::string>();
    auto cat_topics = std::make_shared<std::vector<std::string>>();
    auto* cat = mcap_cmd->add_subcommand("cat", "every message as a JSON line (navint types decoded)");
    cat->add_option("file", *cat_file, "MCAP file")->required();
    cat->add_option("--topics", *cat_topics, "only these topics (names or wildcards)");
    cat->callback([cat_file, cat_topics] {
        command_result() = app::guarded_main("navint mcap cat", [&] { return run_mcap_cat(*cat_file, *cat_topics); });
    });
}

}  // namespace navint::tools
