// `navint bench pipeline`: the services as separate processes (simulator → visibility → recognizer
// → planner) on a private DDS domain at the simulator's real-time rate, and a monitor that hears
// every stage's output and times it on one clock: per frame, when the world state, the views, the
// low-level intentions (on the recognizer's symbol steps) and the planner's output arrived. Stage
// latencies are differences of arrival times at the monitor (the state's own publication is not
// seen, so "e2e" starts at the state's arrival, which on one host is within a fraction of a ms).
// With --netns each service runs on a "host" of its own: a network namespace joined to the others
// by a bridge, UDP only, discovery through `navint discovery` in another namespace, the monitor in
// this one over a veth of its own (as tests/system/multi_host.sh, for timing).

#include "commands.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/dds/participant.hpp"
#include "navint/planner/planner.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

extern char** environ;

namespace navint::tools {

Scenario make_benchmark_scenario(std::size_t agents, std::uint64_t seed, std::size_t islands_wanted);

namespace {

using Clock = std::chrono::steady_clock;

struct PipelineCli {
    std::size_t agents = 200;
    double duration_s = 60.0;
    std::uint64_t seed = 1;
    bool json = false;
    std::string backend = "cpu";
    unsigned threads = 1;        // per service: the visibility's, the cpu recognizer's, the planner's networks
    std::filesystem::path logs;  // keep the services' logs here (empty: a temporary folder, removed)
    bool netns = false;          // each service in its own network namespace
    unsigned shards = 1;         // recognizer processes, each the actors of id ≡ k mod shards
    unsigned gpus = 0;           // shard k sees GPU k mod gpus only (CUDA_VISIBLE_DEVICES); 0: all
    bool visibility = true;      // false: no visibility service, every pair recognized
    bool every_frame = false;    // the models' symbol period set to the frame period: recognition every frame
};

/// Runs a shell command of the namespace set-up; Error with the command and its output otherwise.
void sh(const std::string& command) {
    const std::string full = command + " 2>&1";
    FILE* pipe = ::popen(full.c_str(), "r");
    if (pipe == nullptr) throw Error("bench pipeline --netns: cannot run '" + command + "'");
    std::string output;
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
    if (::pclose(pipe) != 0) throw Error("bench pipeline --netns: '" + command + "' failed: " + output);
}

/// Network namespaces, one per host, on a bridge in one more; this process's namespace joins the
/// bridge over a veth at .254. Addresses from 198.19.250.0/24 (RFC 2544's range, away from the
/// docker pools and the tests' subnets). Removed when it goes out of scope.
class Hosts {
public:
    static constexpr const char* kSubnet = "198.19.250";
    explicit Hosts(const std::vector<std::string>& hosts) : tag_("nvb" + std::to_string(::getpid() % 100000)) {
        if (::geteuid() != 0) throw Error("bench pipeline --netns: network namespaces need root (CAP_NET_ADMIN)");
        if (std::system("command -v ip > /dev/null") != 0)
            throw Error("bench pipeline --netns: needs the ip command (Debian: iproute2)");
        if (std::system(("ip -4 addr | grep -q ' " + std::string(kSubnet) + ".'").c_str()) == 0)
            throw Error("bench pipeline --netns: " + std::string(kSubnet) + ".0/24 is in use on this host");
        try {
            sh("ip netns add " + tag_ + "-sw");
            made_.push_back(tag_ + "-sw");
            const std::string sw = "ip netns exec " + tag_ + "-sw ";
            sh(sw + "ip link add br0 type bridge && " + sw + "ip link set br0 up");
            for (std::size_t i = 0; i < hosts.size(); ++i) {
                const std::string ns = tag_ + "-" + hosts[i], veth = tag_ + std::to_string(i + 1);
                sh("ip netns add " + ns);
                made_.push_back(ns);
                sh("ip link add " + veth + " type veth peer name p" + veth + " && ip link set " + veth + " netns " +
                   ns + " && ip link set p" + veth + " netns " + tag_ + "-sw && " + sw + "ip link set p" + veth +
                   " master br0 up");
                const std::string in = "ip netns exec " + ns + " ";
                sh(in + "ip addr add " + address(i) + "/24 dev " + veth + " && " + in + "ip link set " + veth +
                   " up && " + in + "ip link set lo up");
            }
            const std::string veth = tag_ + "m";
            monitor_veth_ = veth;
            sh("ip link add " + veth + " type veth peer name p" + veth + " && ip link set p" + veth + " netns " + tag_ +
               "-sw && " + sw + "ip link set p" + veth + " master br0 up && ip addr add " + kSubnet + ".254/24 dev " +
               veth + " && ip link set " + veth + " up");
        } catch (...) {
            remove();
            throw;
        }
    }
    Hosts(const Hosts&) = delete;
    Hosts& operator=(const Hosts&) = delete;
    ~Hosts() { remove(); }
    /// The address of the i-th host.
    static std::string address(std::size_t i) { return std::string(kSubnet) + "." + std::to_string(i + 1); }
    /// The command prefix that runs a program on `host`.
    std::vector<std::string> on(const std::string& host) const { return {"ip", "netns", "exec", tag_ + "-" + host}; }

private:
    void remove() {
        for (const auto& ns : made_) {
            // What still runs in a namespace is killed with it (a child the benchmark lost).
            [[maybe_unused]] const int killed =
                std::system(("ip netns pids " + ns + " 2>/dev/null | xargs -r kill -9").c_str());
            [[maybe_unused]] const int removed = std::system(("ip netns del " + ns + " 2>/dev/null").c_str());
        }
        made_.clear();
        if (!monitor_veth_.empty()) {
            [[maybe_unused]] const int removed = std::system(("ip link del " + monitor_veth_ + " 2>/dev/null").c_str());
            monitor_veth_.clear();
        }
    }
    std::string tag_;
    std::vector<std::string> made_;
    std::string monitor_veth_;
};

/// Arrival times per frame of each stage's output.
struct Arrivals {
    std::mutex mutex;
    std::map<std::uint64_t, Clock::time_point> state, views, low, high;  // low: once every shard's is in
    std::map<std::uint64_t, unsigned> low_shards;                        // shards heard per frame
    std::map<std::uint64_t, std::size_t> low_pairs;                      // pairs in them, per frame
    std::map<std::uint16_t, std::uint64_t> recognizer_dropped;           // per shard, as it last reported
    std::uint64_t last_state_frame = 0;
};

/// What follows `marker` on the first line of `log` that holds it.
std::optional<std::string> logged_after(const std::string& log, const std::string& marker) {
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
        const auto at = line.find(marker);
        if (at != std::string::npos) return line.substr(at + marker.size());
    }
    return std::nullopt;
}

/// The CUDA device a recognizer's log says it runs on ("... cuda backend on NVIDIA H100 80GB HBM3,
/// PCI 0000:1b:00.0, 79.2 GiB, symbol period ..."); nullopt for another backend or no such line.
std::optional<std::string> logged_device(const std::string& log) {
    const std::optional<std::string> rest = logged_after(log, " backend on ");
    if (!rest) return std::nullopt;
    return rest->substr(0, rest->find(", symbol period"));
}

/// A recognizer's time per symbol step (ms), from the line navint-recognizer logs when it stops:
/// the first step, the mean, the slowest after the first; nullopt where there is no such line.
std::optional<nlohmann::json> logged_recognizer_steps(const std::string& log) {
    const std::optional<std::string> rest = logged_after(log, "per symbol step: first ");
    double first = 0.0, mean = 0.0, slowest = 0.0;
    if (!rest ||
        std::sscanf(rest->c_str(), "%lf ms, mean %lf ms, slowest after it %lf ms", &first, &mean, &slowest) != 3)
        return std::nullopt;
    return nlohmann::json{{"first_ms", first}, {"mean_ms", mean}, {"slowest_after_first_ms", slowest}};
}

/// The planner's time per processed frame in its inputs, step and publishing (ms), from the line
/// navint-planner logs when it stops.
std::optional<nlohmann::json> logged_planner_phases(const std::string& log) {
    const std::optional<std::string> rest = logged_after(log, "per frame processed: inputs ");
    double inputs = 0.0, step = 0.0, publish = 0.0;
    if (!rest || std::sscanf(rest->c_str(), "%lf ms, step %lf ms, publish %lf ms", &inputs, &step, &publish) != 3)
        return std::nullopt;
    nlohmann::json phases{{"inputs_ms", inputs}, {"step_ms", step}, {"publish_ms", publish}};
    // The step by part, where the planner logs it.
    const std::optional<std::string> parts = logged_after(log, "the step per frame: intentions ");
    double intentions = 0.0, hiding = 0.0, groups = 0.0, networks = 0.0;
    int threads = 0;
    if (parts && std::sscanf(parts->c_str(), "%lf ms, hiding %lf ms, groups %lf ms, networks %lf ms on %d threads",
                             &intentions, &hiding, &groups, &networks, &threads) == 5) {
        phases["step_parts_ms"] = {
            {"intentions", intentions}, {"hiding", hiding}, {"groups", groups}, {"networks", networks}};
        phases["networks_threads"] = threads;
        phases["groups_beside_networks"] =
            parts->find(planner::PlannerStepTimes::kGroupsBesideNote) != std::string::npos;
    }
    // How many follows the groups were made of and how many groups formed or broke up, per frame.
    const std::optional<std::string> counts = logged_after(log, "the follow groups per frame: ");
    double follows = 0.0, events = 0.0;
    if (counts && std::sscanf(counts->c_str(), "%lf follows, %lf groups", &follows, &events) == 2)
        phases["groups_per_frame"] = {{"follows", follows}, {"events", events}};
    return phases;
}

/// A child process; SIGINT and a wait when it goes out of scope.
class Child {
public:
    /// `program args`, or `prefix… program args` (a namespace's `ip netns exec NS`), found on PATH.
    Child(const std::filesystem::path& program, const std::vector<std::string>& args, const std::string& log,
          const std::vector<std::string>& prefix = {}) {
        std::vector<std::string> all = prefix;
        all.push_back(program.string());
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : all) argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t actions;
        posix_spawn_file_actions_init(&actions);
        posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
        const int rc = posix_spawnp(&pid_, all.front().c_str(), &actions, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&actions);
        if (rc != 0) throw Error("cannot start " + program.string() + ": " + std::strerror(rc));
    }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;
    ~Child() { stop(); }
    /// Whether it is still running.
    bool running() {
        if (pid_ <= 0) return false;
        int status = 0;
        if (waitpid(pid_, &status, WNOHANG) == pid_) {
            pid_ = -1;
            return false;
        }
        return true;
    }
    /// Its peak resident memory so far (VmHWM), MB; nullopt once it ended or where /proc has none.
    std::optional<double> peak_rss_mb() const {
        if (pid_ <= 0) return std::nullopt;
        std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
        for (std::string line; std::getline(status, line);) {
            if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
        }
        return std::nullopt;
    }
    void stop() {
        if (pid_ <= 0) return;
        ::kill(pid_, SIGINT);
        for (int i = 0; i < 50 && running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
        if (pid_ > 0) {
            ::kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
            pid_ = -1;
        }
    }

private:
    pid_t pid_ = -1;
};

struct Percentiles {
    std::size_t samples = 0;
    double p50 = 0.0, p99 = 0.0, max = 0.0;
};

Percentiles percentiles(std::vector<double> ms) {
    Percentiles p;
    p.samples = ms.size();
    if (ms.empty()) return p;
    std::sort(ms.begin(), ms.end());
    auto at = [&](double q) {
        return ms[std::min(ms.size() - 1, static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1) + 0.5))];
    };
    p.p50 = at(0.5);
    p.p99 = at(0.99);
    p.max = ms.back();
    return p;
}

/// Latencies (ms) from `from` to `to` for every frame both have.
std::vector<double> between(const std::map<std::uint64_t, Clock::time_point>& from,
                            const std::map<std::uint64_t, Clock::time_point>& to) {
    std::vector<double> out;
    for (const auto& [frame, t] : to) {
        const auto f = from.find(frame);
        if (f != from.end()) out.push_back(std::chrono::duration<double, std::milli>(t - f->second).count());
    }
    return out;
}

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

int run_bench_pipeline(const PipelineCli& c) {
    logging::setup("warn");
    if (c.gpus > c.shards) {
        throw ConfigError(fmt::format("--gpus {}: more GPUs than the {} recognizer shard{} to put on them (--shards)",
                                      c.gpus, c.shards, c.shards == 1 ? "" : "s"));
    }
    app::install_signal_handlers();
    const std::filesystem::path bin = std::filesystem::canonical("/proc/self/exe").parent_path();
    for (const char* p : {"navint-simulator", "navint-visibility", "navint-recognizer", "navint-planner"}) {
        if (!std::filesystem::exists(bin / p)) throw Error("bench pipeline: " + (bin / p).string() + " is missing");
    }
    const std::filesystem::path dir = c.logs.empty() ? std::filesystem::temp_directory_path() /
                                                           ("navint_bench_pipeline_" + std::to_string(::getpid()))
                                                     : c.logs;
    std::filesystem::create_directories(dir);
    const std::filesystem::path scenario_file = dir / "scenario.json";
    const Scenario scenario = make_benchmark_scenario(c.agents, c.seed, 0);
    save_scenario(scenario, scenario_file);
    // A domain of its own (100–149, outside the tests' ranges: tests/integration/dds_test.hpp).
    const int domain = 100 + static_cast<int>(::getpid() % 50);
    ::setenv("NAVINT_DOMAIN", std::to_string(domain).c_str(), 1);
    ::setenv("NAVINT_LOG_LEVEL", "info", 1);

    // --netns: a host per service and one for the discovery server; UDP only (shared memory would
    // cross the namespaces), for the services and this monitor alike.
    std::optional<Hosts> hosts;
    std::optional<Child> discovery;
    auto on = [&hosts](const std::string& host) { return hosts ? hosts->on(host) : std::vector<std::string>{}; };
    if (c.netns) {
        const std::filesystem::path udp_only =
            std::filesystem::path(NAVINT_SOURCE_DEPLOY_DIR) / "profiles" / "udp_only.xml";
        if (!std::filesystem::exists(udp_only))
            throw Error("bench pipeline --netns: " + udp_only.string() + " is missing");
        hosts.emplace(std::vector<std::string>{"ds", "sim", "vis", "rec", "plan"});
        const std::string server = Hosts::address(0) + ":11811";
        ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", udp_only.c_str(), 1);
        ::setenv("NAVINT_DISCOVERY_SERVER", server.c_str(), 1);
        discovery.emplace(bin / "navint", std::vector<std::string>{"discovery", "--id", "0", "--listen", server},
                          dir.string() + "/discovery.log", on("ds"));
    }

    dds::ParticipantOptions o;
    o.name = "navint-bench-pipeline";
    o.domain_id = domain;
    dds::Participant monitor(o);
    Arrivals arrivals;
    auto stamp = [&arrivals](std::map<std::uint64_t, Clock::time_point>& where, std::uint64_t frame) {
        const auto now = Clock::now();
        std::lock_guard lock(arrivals.mutex);
        where.emplace(frame, now);
    };
    auto state_reader = monitor.reader(dds::topics::world_state, [&](const msg::WorldState& s) {
        stamp(arrivals.state, s.frame());
        std::lock_guard lock(arrivals.mutex);
        arrivals.last_state_frame = std::max(arrivals.last_state_frame, s.frame());
    });
    auto views_reader =
        monitor.reader(dds::topics::visibility_views, [&](const msg::Views& v) { stamp(arrivals.views, v.frame()); });
    auto low_reader = monitor.reader(dds::topics::intent_low, [&](const msg::LowLevelIntents& l) {
        {
            std::lock_guard lock(arrivals.mutex);
            auto& dropped = arrivals.recognizer_dropped[l.shard()];
            dropped = std::max(dropped, l.dropped_frames());
            arrivals.low_pairs[l.frame()] += l.pairs().size();
            if (++arrivals.low_shards[l.frame()] < c.shards) return;
        }
        stamp(arrivals.low, l.frame());
    });
    auto high_reader = monitor.reader(dds::topics::intent_high,
                                      [&](const msg::HighLevelIntents& h) { stamp(arrivals.high, h.frame()); });

    const std::string logs = dir.string() + "/";
    const std::string threads = std::to_string(c.threads);
    // --every-frame: the default models with their symbol period set to the frame period, so the
    // recognizers step on every frame (a measure of throughput: the models were trained on their own period).
    std::vector<std::string> model_args;
    if (c.every_frame) {
        ModelSet models = load_model_set(scenarios_dir() / "models" / "default.json");
        models.symbol_period_s = 1.0 / scenario.physics_hz;
        const std::filesystem::path every = dir / "models_every_frame.json";
        save_model_set(models, every);
        model_args = {"--models", every.string()};
    }
    const unsigned processes = (c.visibility ? 3 : 2) + c.shards;  // the services, the simulator included
    std::optional<Child> visibility;
    if (c.visibility)
        visibility.emplace(bin / "navint-visibility", std::vector<std::string>{"--threads", threads},
                           logs + "visibility.log", on("vis"));
    std::vector<std::unique_ptr<Child>> recognizers;
    std::vector<std::string> recognizer_logs;
    for (unsigned k = 0; k < c.shards; ++k) {
        std::vector<std::string> args{"--backend", c.backend, "--threads", threads};
        args.insert(args.end(), model_args.begin(), model_args.end());
        std::vector<std::string> prefix = on("rec");
        std::string log = logs + "recognizer.log";
        if (c.shards > 1) {
            args.insert(args.end(), {"--shard", fmt::format("{}/{}", k, c.shards)});
            log = logs + fmt::format("recognizer_{}.log", k);
        }
        if (c.gpus > 0) prefix.insert(prefix.end(), {"env", fmt::format("CUDA_VISIBLE_DEVICES={}", k % c.gpus)});
        recognizers.push_back(std::make_unique<Child>(bin / "navint-recognizer", args, log, prefix));
        recognizer_logs.push_back(log);
    }
    Child planner(bin / "navint-planner", {"--threads", threads}, logs + "planner.log", on("plan"));
    // Waits for the services and this monitor before its first frame: as many readers as there are
    // processes (the monitor in the simulator's place).
    Child simulator(bin / "navint-simulator",
                    {scenario_file.string(), "--mode", "realtime", "--duration", std::to_string(c.duration_s),
                     "--wait-for-readers", std::to_string(processes)},
                    logs + "simulator.log", on("sim"));
    app::StatusLine status(stderr, std::chrono::seconds(1));
    const double hz = scenario.physics_hz;
    const auto expected_frames = static_cast<std::uint64_t>(std::llround(c.duration_s * hz));
    const auto started = Clock::now();
    while (simulator.running() && !app::shutdown_requested()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        std::uint64_t frame = 0;
        {
            std::lock_guard lock(arrivals.mutex);
            frame = arrivals.last_state_frame;
        }
        status.update(fmt::format("{} ships, frame {} of {}", c.agents, frame, expected_frames),
                      static_cast<double>(frame) / static_cast<double>(std::max<std::uint64_t>(1, expected_frames)));
        if (Clock::now() - started > std::chrono::duration<double>(c.duration_s + 120.0)) {
            throw Error("bench pipeline: the simulator did not finish " + std::to_string(c.duration_s) +
                        " s in time (logs in " + dir.string() + ")");
        }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last outputs arrive
    status.finish();
    nlohmann::json recognizer_rss = nlohmann::json::array();  // per shard, before they are stopped
    for (const auto& r : recognizers) {
        const auto mb = r->peak_rss_mb();
        recognizer_rss.push_back(mb ? nlohmann::json(std::round(*mb)) : nlohmann::json(nullptr));
    }
    simulator.stop();
    planner.stop();
    for (auto& r : recognizers) r->stop();
    nlohmann::json recognizer_devices = nlohmann::json::array();  // per shard: the card it took, from its log
    nlohmann::json recognizer_steps = nlohmann::json::array();    // per shard: its symbol steps' times
    for (const std::string& log : recognizer_logs) {
        const std::optional<std::string> d = logged_device(log);
        recognizer_devices.push_back(d ? nlohmann::json(*d) : nlohmann::json(nullptr));
        const std::optional<nlohmann::json> steps = logged_recognizer_steps(log);
        recognizer_steps.push_back(steps ? *steps : nlohmann::json(nullptr));
    }
    const std::optional<nlohmann::json> planner_phases = logged_planner_phases(logs + "planner.log");
    if (visibility) visibility->stop();
    if (discovery) discovery->stop();

    std::lock_guard lock(arrivals.mutex);
    // A frame is dropped when the stage that handles every frame (visibility) never answered it
    // (the recognizer and planner answer on symbol steps only); without it, when a recognizer
    // shard's worker skipped it (each counts those in every sample: the most any shard skipped).
    // A state the monitor itself never heard is counted apart.
    std::uint64_t dropped = 0, unheard = 0;
    std::vector<std::uint64_t> dropped_first;  // the first few, to tell start-up from load
    for (std::uint64_t f = 1; f <= arrivals.last_state_frame; ++f) {
        if (!arrivals.state.count(f)) ++unheard;
        if (c.visibility && !arrivals.views.count(f)) {
            ++dropped;
            if (dropped_first.size() < 10) dropped_first.push_back(f);
        }
    }
    // With recognition on every frame, a frame a recognizer skipped is dropped too.
    if (!c.visibility || c.every_frame) {
        for (const auto& [shard, n] : arrivals.recognizer_dropped) dropped = std::max(dropped, n);
    }
    // Which frames the monitor heard no intentions for from every shard (with recognition on every
    // frame): the skipped ones among them, and those before the recognizers' first step or whose
    // sample the monitor missed; the first few, to tell start-up from load.
    std::vector<std::uint64_t> unanswered_first;
    for (std::uint64_t f = 1; c.every_frame && f <= arrivals.last_state_frame && unanswered_first.size() < 10; ++f) {
        if (!arrivals.low.count(f)) unanswered_first.push_back(f);
    }
    // The wall time the states took to arrive (a simulator slower than real time takes longer than
    // --duration): rates are per second of it.
    double wall_s = c.duration_s;
    if (arrivals.state.size() >= 2) {
        wall_s =
            std::chrono::duration<double>(arrivals.state.rbegin()->second - arrivals.state.begin()->second).count() *
            static_cast<double>(arrivals.state.size()) / static_cast<double>(arrivals.state.size() - 1);
    }
    double mean_pairs = 0.0;  // pairs with an intention per recognition step, every shard's together
    for (const auto& [frame, n] : arrivals.low_pairs) mean_pairs += static_cast<double>(n);
    if (!arrivals.low_pairs.empty()) mean_pairs /= static_cast<double>(arrivals.low_pairs.size());
    const auto visibility_ms = percentiles(between(arrivals.state, arrivals.views));
    const auto recognizer_ms = percentiles(between(arrivals.state, arrivals.low));
    const auto planner_ms = percentiles(between(arrivals.low, arrivals.high));
    const auto e2e_ms = percentiles(between(arrivals.state, arrivals.high));
    auto stage = [](const Percentiles& p) {
        return nlohmann::json{
            {"samples", p.samples}, {"p50_ms", round3(p.p50)}, {"p99_ms", round3(p.p99)}, {"max_ms", round3(p.max)}};
    };
    nlohmann::json out = {
        {"agents", c.agents},
        {"rate_hz", hz},
        {"duration_s", c.duration_s},
        {"frames", arrivals.last_state_frame},
        {"dropped_frames", dropped},
        {"dropped_frame_numbers", dropped_first},
        {"frames_without_intentions", c.every_frame ? nlohmann::json(unanswered_first) : nlohmann::json(nullptr)},
        {"states_unheard_by_monitor", unheard},
        {"recognition_steps", arrivals.low.size()},
        {"recognition_steps_per_s", round3(static_cast<double>(arrivals.low.size()) / wall_s)},
        {"state_frames_per_s", round3(static_cast<double>(arrivals.state.size()) / wall_s)},
        {"recognition_every_frame", c.every_frame},
        {"intent_pairs_per_step", round3(mean_pairs)},
        // Every frame asked: the frames the recognizers kept up with, from their own count of those
        // they skipped (in every sample), so a monitor too slow to hear every sample still gives it.
        {"frames_recognized_per_s",
         c.every_frame ? nlohmann::json(round3(static_cast<double>(arrivals.last_state_frame -
                                                                   std::min(dropped, arrivals.last_state_frame)) /
                                               wall_s))
                       : nlohmann::json(nullptr)},
        {"e2e_p50_ms", round3(e2e_ms.p50)},
        {"e2e_p99_ms", round3(e2e_ms.p99)},
        {"stages",
         {{"state_to_views", stage(visibility_ms)},
          {"state_to_intent_low", stage(recognizer_ms)},
          {"intent_low_to_intent_high", stage(planner_ms)},
          {"state_to_intent_high", stage(e2e_ms)}}},
        {"backend", c.backend},
        {"recognizer_peak_rss_mb", recognizer_rss},
        // The planner's own account of a processed frame (its log at exit): inputs, step, publishing.
        {"planner_ms_per_frame", planner_phases ? *planner_phases : nlohmann::json(nullptr)},
        {"recognizer_devices", recognizer_devices},
        // Each recognizer's own account of its symbol steps (its log at exit): the first, the mean,
        // the slowest after the first.
        {"recognizer_ms_per_step", recognizer_steps},
        {"gpus", c.gpus},
        {"threads_per_service", c.threads},
        {"shards", c.shards},
        {"processes", processes},
        {"visibility", c.visibility},
        {"dropped_by", !c.visibility   ? "recognizer (frames its worker skipped)"
                       : c.every_frame ? "visibility (no views for the frame) or recognizer (frames it skipped)"
                                       : "visibility (no views for the frame)"},
        {"hosts",
         c.netns ? "a network namespace per service, UDP, a discovery server" : "one (shared memory and UDP)"}};
    if (!c.visibility) out["stages"].erase("state_to_views");
    if (c.json) {
        std::printf("%s\n", out.dump().c_str());
    } else {
        std::printf("%zu ships at %.0f Hz for %.0f s, services as %u processes%s%s: %llu frames, %llu dropped%s\n",
                    c.agents, hz, c.duration_s, processes,
                    c.shards > 1 ? fmt::format(" ({} recognizer shards)", c.shards).c_str() : "",
                    c.netns ? " on network namespaces" : "", static_cast<unsigned long long>(arrivals.last_state_frame),
                    static_cast<unsigned long long>(dropped),
                    unheard > 0 ? fmt::format(" ({} states not heard by the monitor)", unheard).c_str() : "");
        if (!dropped_first.empty())
            std::printf("  dropped: frames %s\n", fmt::format("{}", fmt::join(dropped_first, ", ")).c_str());
        const auto line = [](const char* what, const Percentiles& p) {
            std::printf("  %-34s %6zu samples  p50 %7.2f ms  p99 %7.2f ms  max %7.2f ms\n", what, p.samples, p.p50,
                        p.p99, p.max);
        };
        std::printf("  recognition steps: %zu (%.1f per s%s), %.0f pairs with an intention per step\n",
                    arrivals.low.size(), static_cast<double>(arrivals.low.size()) / wall_s,
                    c.every_frame ? ", every frame asked" : ", one per symbol period", mean_pairs);
        std::vector<std::string> rss;
        for (const auto& mb : recognizer_rss)
            rss.push_back(mb.is_null() ? "?" : fmt::format("{:.0f}", mb.get<double>()));
        std::printf("  recognizer peak memory (resident): %s MB\n", fmt::format("{}", fmt::join(rss, ", ")).c_str());
        for (std::size_t k = 0; k < recognizer_devices.size(); ++k) {
            if (!recognizer_devices[k].is_null())
                std::printf("  recognizer %zu on %s\n", k, recognizer_devices[k].get<std::string>().c_str());
        }
        if (c.visibility) line("state -> views (visibility)", visibility_ms);
        line("state -> intent/low (recognizer)", recognizer_ms);
        line("intent/low -> intent/high (planner)", planner_ms);
        line("state -> intent/high (end to end)", e2e_ms);
    }
    if (c.logs.empty()) std::filesystem::remove_all(dir);
    return 0;
}

}  // namespace

void add_bench_pipeline_command(CLI::App& bench) {
    auto c = std::make_shared<PipelineCli>();
    auto* cmd = bench.add_subcommand(
        "pipeline", "latency and dropped frames of simulator -> visibility -> recognizer -> planner as processes");
    cmd->add_option("--agents", c->agents, "ships in the generated world")
        ->check(navint::cli::fleet_size)
        ->capture_default_str();
    cmd->add_option("--duration", c->duration_s, "simulated (= wall) seconds to run")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_option("--seed", c->seed, "seed of the generated world")->capture_default_str();
    cmd->add_option("--backend", c->backend, "recognizer backend")
        ->check(CLI::IsMember({"cpu", "serial", "cuda", "auto"}))
        ->capture_default_str();
    cmd->add_option("--threads", c->threads,
                    "threads of the visibility service, of the cpu recognizer and of the planner's networks each "
                    "(0: one per core, the planner's at most 8; the "
                    "services share this host's cores, and a service whose threads wait for a busy core is slower "
                    "than one on a thread of its own)")
        ->capture_default_str();
    cmd->add_option("--logs", c->logs, "keep each service's log in this folder (default: a temporary one, removed)");
    cmd->add_flag("--netns", c->netns,
                  "each service on a host of its own: a network namespace, UDP only, discovery through a server "
                  "(needs root and iproute2)");
    cmd->add_option("--shards", c->shards,
                    "recognizer processes, shard k of N taking the actors whose id is k mod N (the planner merges "
                    "them); state -> intent/low is timed to the last shard's")
        ->check(CLI::Range(1U, 64U))
        ->capture_default_str();
    cmd->add_option("--gpus", c->gpus,
                    "spread the shards over G GPUs: shard k sees GPU k mod G only (CUDA_VISIBLE_DEVICES); "
                    "0: each sees them all")
        ->check(CLI::Range(0U, 64U))
        ->capture_default_str();
    cmd->add_flag("!--no-visibility", c->visibility,
                  "without the visibility service: every pair is recognized (global knowledge), and a frame is "
                  "dropped when a recognizer's worker skipped it");
    cmd->add_flag("--every-frame", c->every_frame,
                  "recognize on every frame: the recognizers get the default models with their symbol period set "
                  "to the frame period (throughput, not the trained models' behaviour); without visibility, a frame "
                  "a recognizer could not keep up with counts as dropped");
    cmd->add_flag("--json", c->json, "one JSON object");
    cmd->callback(
        [c] { command_result() = app::guarded_main("navint bench pipeline", [&] { return run_bench_pipeline(*c); }); });
}

}  // namespace navint::tools
