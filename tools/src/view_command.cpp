// `navint view`: the live map in a browser. A local web server (cpp-httplib) serves one page
// (view_page.hpp) and a JSON snapshot of the system built from navint's topics — heard on the wire
// like any other participant, or played from an MCAP recording with its timing.

#include "commands.hpp"
#include "dds_cli.hpp"
#include "view_page.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/mcap.hpp"
#include "navint/dds/sample_json.hpp"
#include "navint/dds/spy.hpp"

#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

namespace navint::tools {

namespace {

using nlohmann::json;

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// What the page draws, from decoded samples of navint's topics.
class Snapshot {
public:
    void on(const std::string& topic, const json& sample) {
        std::lock_guard lock(mutex_);
        if (ends_with(topic, "navint/world/map")) {
            map_ = sample;
        } else if (ends_with(topic, "navint/world/agents")) {
            agents_ = json::object();
            for (const auto& a : sample["agents"])
                agents_[std::to_string(a["id"].get<std::uint32_t>())] = {{"name", a["name"]}, {"class", a["class"]}};
        } else if (ends_with(topic, "navint/world/state")) {
            state_ = sample;
        } else if (ends_with(topic, "navint/intent/low")) {
            shards_[sample["shard"].get<int>()] = sample["pairs"];
        } else if (ends_with(topic, "navint/intent/high")) {
            high_ = sample;
        } else if (ends_with(topic, "navint/alerts")) {
            alerts_.push_back(sample);
            while (alerts_.size() > 30) alerts_.pop_front();
        }
    }
    std::string dump() const {
        std::lock_guard lock(mutex_);
        json intents = json::array();
        for (const auto& [shard, pairs] : shards_) {
            for (const auto& p : pairs) intents.push_back(p);
        }
        json alerts = json::array();
        for (const auto& a : alerts_) alerts.push_back(a);
        return json{{"map", map_},        {"agents", agents_}, {"state", state_},
                    {"intents", intents}, {"high", high_},     {"alerts", alerts}}
            .dump();
    }

private:
    mutable std::mutex mutex_;
    json map_ = nullptr, agents_ = json::object(), state_ = nullptr, high_ = nullptr;
    std::map<int, json> shards_;
    std::deque<json> alerts_;
};

struct ViewCli {
    int port = 8080;
    std::string bind = "127.0.0.1";
    ConnectionCli connection;
    std::string mcap_file;
    double rate = 1.0;
    std::optional<double> seconds;
};

/// Plays a recording into the snapshot with its timing (log times) × 1/rate.
void play(const mcap::Contents& c, double rate, Snapshot& snapshot, const std::atomic<bool>& stop) {
    const auto order = in_log_order(c);
    if (order.empty()) return;
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t first = order.front()->log_time_ns;
    for (const mcap::Message* m : order) {
        if (stop) return;
        const auto& ch = c.channels.at(m->channel_id);
        const std::string type = recorded_type(c, ch);
        if (rate > 0.0) {
            std::this_thread::sleep_until(
                start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            std::chrono::duration<double>(static_cast<double>(m->log_time_ns - first) * 1e-9 / rate)));
        }
        if (auto j = dds::decode_json(type, m->data)) snapshot.on(ch.topic, *j);
    }
}

int run_view(const ViewCli& c) {
    logging::setup("warn");
    app::install_signal_handlers();
    Snapshot snapshot;
    std::atomic<bool> stop{false};
    std::unique_ptr<dds::Spy> spy;
    std::optional<mcap::Contents> recording;
    std::thread player;
    if (!c.mcap_file.empty()) {
        recording = mcap::read(c.mcap_file);  // a bad file fails here, before the server starts
        player = std::thread([&] { play(*recording, c.rate, snapshot, stop); });
    } else {
        spy = std::make_unique<dds::Spy>(participant_options(c.connection, "navint-view"));
    }
    httplib::Server server;
    server.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(kViewPage, "text/html"); });
    server.Get("/snapshot", [&](const httplib::Request&, httplib::Response& res) {
        res.set_header("Cache-Control", "no-store");
        res.set_content(snapshot.dump(), "application/json");
    });
    if (!server.bind_to_port(c.bind, c.port))
        throw ConfigError("--port " + std::to_string(c.port) + ": cannot listen on " + c.bind + " (in use?)");
    std::thread http([&] { server.listen_after_bind(); });
    std::printf("navint view: http://%s:%d/ (%s); Ctrl-C stops\n", c.bind.c_str(), c.port,
                c.mcap_file.empty() ? ("live, DDS domain " + std::to_string(spy->domain_id())).c_str()
                                    : ("playing " + c.mcap_file).c_str());
    std::fflush(stdout);
    std::set<std::string> subscribed;
    const auto started = std::chrono::steady_clock::now();
    while (!app::shutdown_requested()) {
        if (spy) {
            for (const auto& e : spy->endpoints()) {
                if (!e.writer || subscribed.count(e.topic) || !dds::is_navint_type(e.type)) continue;
                const std::string topic = e.topic, type = e.type;
                spy->subscribe(
                    topic, [&snapshot, topic, type](std::span<const std::uint8_t> cdr, const dds::Spy::SampleMeta&) {
                        if (auto j = dds::decode_json(type, cdr)) snapshot.on(topic, *j);
                    });
                subscribed.insert(topic);
            }
        }
        if (c.seconds && std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > *c.seconds)
            break;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    stop = true;
    server.stop();
    http.join();
    if (player.joinable()) player.join();
    return 0;
}

}  // namespace

void add_view_command(CLI::App& app) {
    auto c = std::make_shared<ViewCli>();
    auto* view = app.add_subcommand(
        "view", "live map in the browser: land, ships, intentions, plans, alerts, threat (or play an MCAP file)");
    view->add_option("--port", c->port, "HTTP port")->check(CLI::Range(1, 65535))->capture_default_str();
    view->add_option("--bind", c->bind, "address to listen on (0.0.0.0: every interface)")->capture_default_str();
    add_connection_options(view, c->connection);
    view->add_option("--mcap", c->mcap_file, "play this recording instead of listening live")->check(CLI::ExistingFile);
    view->add_option("--rate", c->rate, "playback speed (0: at once)")
        ->check(navint::cli::non_negative)
        ->capture_default_str();
    view->add_option("--seconds", c->seconds, "stop after this many seconds");
    view->callback([c] { command_result() = app::guarded_main("navint view", [&] { return run_view(*c); }); });
}

}  // namespace navint::tools
