// `navint bench recognize`: one whole recognition frame (every ship's state in, the intentions of
// all N·(N−1) ordered pairs out) per backend and fleet size, the thesis's Figure 4.3 and beyond.
//
// The fleet is the worst case: every ship within the model set's recognition range of every other
// (a square of side (range − 600 m)/√2), so every pair is symbolized, filtered and selected every
// frame. Ships move on straight lines with small random turns; 16 frames are generated up front and
// replayed in a loop, so generating them is not timed. The serial baseline runs the thesis's
// algorithm: every pair and model one at a time, the forward algorithm over the whole sliding
// window recomputed each step (window of --serial-window symbols); cpu and cuda run the model
// file's filter. With --in-view K, each step goes through the frame recognizer with the list of
// pairs in view, as the recognizer service steps with local views (every ship seen by K others),
// and then the core alone over the same lists (core_ms_per_frame).

#include "commands.hpp"
#include "svg_plot.hpp"

#include "navint/common/app.hpp"
#include "navint/common/error.hpp"
#include "navint/common/logging.hpp"
#include "navint/common/model.hpp"
#include "navint/kernels/frame_recognizer.hpp"
#include "navint/kernels/random_fleet.hpp"
#include "navint/kernels/recognizer.hpp"

#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>

namespace navint::tools {

namespace {

struct BenchRecognizeOptions {
    std::vector<std::string> backends{"serial", "cpu", "cuda"};
    std::vector<std::size_t> agents{10, 32, 100, 316, 1000, 3162, 10000};
    std::string models;
    double seconds = 1.0;
    double max_frame_s = 3.0;
    int serial_window = 45;
    std::uint64_t seed = 1;
    bool json = false;
    std::string plot;
    std::string fleets;                           // write each size's frames here (for tools/torch_peer.py)
    std::optional<std::size_t> cuda_chunk_pairs;  // the CUDA core's default where not given
    bool cpu_baseline = false;                    // the cpu core's baseline x86-64 build
    std::size_t in_view = 0;                      // > 0: through a FrameRecognizer, each ship seen by this many
};

constexpr int kFrames = 16;
constexpr std::size_t kCountedSteps = 64;  // steps whose recognized counts a --fleets run reports

std::string filter_name(const ModelSet& m) {
    std::ostringstream s;
    if (m.filter.mode == FilterConfig::Mode::window) {
        s << "window:" << m.filter.window_symbols;
    } else {
        s << "forgetting:" << m.filter.forgetting;
    }
    return s.str();
}

/// The most hidden states of any model.
int max_states(const ModelSet& m) {
    int states = 0;
    for (const auto& h : m.models) states = std::max(states, h.states);
    return states;
}

/// Bytes one frame must move through device memory per pair (the floor's numerator): each pair's
/// filter state (α in half precision, the scores in float) read and written, its count, symbol and
/// result written, the result read once by the compaction. The emission table is read through the
/// cache (it fits in L2) and not counted.
double bytes_per_pair(const ModelSet& m) {
    const int states = max_states(m);
    const double models = static_cast<double>(m.models.size());
    const double common = 8.0 /* count */ + 4.0 /* symbol */ + 4.0 + 4.0 /* result, written and read */;
    if (m.filter.mode == FilterConfig::Mode::window) {
        return common + 2.0 * m.filter.window_symbols /* ring read */ + 2.0 + 4.0 * models /* score written */;
    }
    return common + 2.0 * 4.0 * models * kernels::cuda_state_words(states) /* α: two halves a word */ +
           2.0 * 4.0 * models /* score */;
}

/// Host bytes the CPU implementations hold per pair (to refuse sizes that do not fit in memory).
double host_bytes_per_pair(const ModelSet& m, bool serial) {
    const int states = max_states(m);
    const double models = static_cast<double>(m.models.size());
    if (serial) return 160.0 + 8.0 * models * (states + 1) + 24.0 * models + 4.0 * m.filter.window_symbols;
    return 40.0 + 2.0 * models * states /* α */ + 4.0 * models /* score */ + 2.0 * m.filter.window_symbols;
}

/// Device bytes the CUDA implementation would hold for `pairs` pairs (not bytes_per_pair, which is
/// the traffic of a frame: α and the scores read and written).
double cuda_bytes(const ModelSet& m, std::size_t pairs) {
    const int window = m.filter.mode == FilterConfig::Mode::window ? m.filter.window_symbols : 0;
    return static_cast<double>(
        kernels::cuda_state_bytes(pairs, static_cast<int>(m.models.size()), max_states(m), window));
}

double physical_memory_bytes() {
    return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
}

struct Measurement {
    double ms_per_frame = 0.0;  // median
    int warm_steps = 0;         // symbol steps before timing (a window fills after W)
    double prepare_ms = 0.0;    // RecognitionCore::prepare: the pairs' state allocated for the layout
    double first_step_ms = 0.0;
    int frames = 0;
    double recognized = 0.0;                      // mean pairs with an intention per frame
    std::vector<std::size_t> recognized_by_step;  // the first kCountedSteps steps, warm-up included
    std::size_t device_bytes = 0;
    std::size_t pairs_in_view = 0;   // measure_in_view: the pairs listed a step (those drawn, self-pairs left out)
    double core_ms_per_frame = 0.0;  // measure_in_view: the core's step_listed alone over the same lists (median)
};

/// The frames of a fleet as `measure` replays them.
std::vector<std::vector<kernels::pair_math::Ship>> fleet_frames(std::size_t agents, double range_m,
                                                                std::uint64_t seed) {
    const double side = std::max(100.0, (range_m - 600.0) / std::sqrt(2.0));
    kernels::RandomFleet fleet(agents, side, seed);
    std::vector<std::vector<kernels::pair_math::Ship>> frames;
    for (int f = 0; f < kFrames; ++f) {
        frames.emplace_back(fleet.ships().begin(), fleet.ships().end());
        fleet.advance(2.0);
    }
    return frames;
}

/// Writes the frames as raw little-endian float64, [frame][ship][x, y, hx, hy, speed], to
/// DIR/fleet_N.f64, so that the PyTorch peer recognizes the very same states.
void write_fleet(const std::filesystem::path& dir, const std::vector<std::vector<kernels::pair_math::Ship>>& frames) {
    std::filesystem::create_directories(dir);
    const auto path = dir / ("fleet_" + std::to_string(frames.front().size()) + ".f64");
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr) throw ConfigError(path.string() + ": cannot write: " + std::strerror(errno));
    bool ok = true;
    std::vector<double> row;
    for (const auto& frame : frames) {
        row.clear();
        for (const auto& s : frame) row.insert(row.end(), {s.x, s.y, s.hx, s.hy, s.speed});  // exact tracks: no σ
        ok = ok && std::fwrite(row.data(), sizeof(double), row.size(), f) == row.size();
    }
    ok = std::fclose(f) == 0 && ok;
    if (!ok) throw ConfigError(path.string() + ": write failed");
}

/// Times `one()` (a symbol step: its ms and its pairs with an intention) after a warm-up, into m:
/// the median step, the first step, the steps counted.
template <class Step>
void time_steps(Step&& one, double seconds, int warm_steps, std::size_t counted_steps, Measurement& m) {
    // Warm-up: allocations, caches, module load, and the histories filled (a sliding window costs
    // W forward steps only once it holds W symbols), within a budget of 20 × --seconds.
    double warm_ms = 0.0;
    while (m.warm_steps < std::max(3, warm_steps) && warm_ms < 20000.0 * seconds) {
        const double ms = one().first;
        if (m.warm_steps == 0) m.first_step_ms = ms;
        warm_ms += ms;
        ++m.warm_steps;
    }
    std::vector<double> times;
    double total_ms = 0.0;
    double recognized = 0.0;
    // With --fleets, at least the steps whose counts are reported (within the warm-up's budget).
    auto more_to_count = [&] {
        return m.recognized_by_step.size() < counted_steps && warm_ms + total_ms < 20000.0 * seconds;
    };
    while (times.size() < 3 || total_ms < 1000.0 * seconds || more_to_count()) {
        const auto [ms, found] = one();
        times.push_back(ms);
        total_ms += ms;
        recognized += static_cast<double>(found);
        if (ms > 1000.0 * seconds && times.size() >= 1) break;  // one long frame is measurement enough
    }
    std::sort(times.begin(), times.end());
    const std::size_t n = times.size();
    m.ms_per_frame = n % 2 == 1 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    m.frames = static_cast<int>(n);
    m.recognized = recognized / static_cast<double>(n);
}

using Frames = std::vector<std::vector<kernels::pair_math::Ship>>;

Measurement measure(kernels::RecognitionCore& core, const Frames& frames, double seconds, int warm_steps,
                    std::size_t counted_steps) {
    core.resize(frames.front().size());
    Measurement m;
    using clock = std::chrono::steady_clock;
    const auto prepared = clock::now();
    core.prepare();
    m.prepare_ms = std::chrono::duration<double, std::milli>(clock::now() - prepared).count();
    int k = 0;
    auto one = [&] {
        const auto& before = frames[static_cast<std::size_t>(k % kFrames)];
        const auto& now = frames[static_cast<std::size_t>((k + 1) % kFrames)];
        ++k;
        const auto t0 = clock::now();
        const auto intents = core.step(before, now);
        const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
        if (m.recognized_by_step.size() < kCountedSteps) m.recognized_by_step.push_back(intents.size());
        return std::pair{ms, intents.size()};
    };
    time_steps(one, seconds, warm_steps, counted_steps, m);
    m.device_bytes = core.device_bytes();
    return m;
}

/// As the recognizer service steps with local views: through a FrameRecognizer, each step given
/// the list of (actor, target) pairs in view, every ship seen by `in_view` others drawn anew each
/// step (before the clock starts). A step's time includes making the list into the pairs observed.
/// Then, with a core of its own, the core's step_listed alone over the same lists as pair indices
/// (core_ms_per_frame): the difference is what the frame recognizer adds on the host.
Measurement measure_in_view(const std::function<std::unique_ptr<kernels::RecognitionCore>()>& new_core,
                            const ModelSet& models, const Frames& frames, std::size_t in_view, double seconds,
                            int warm_steps, std::uint64_t seed) {
    const std::size_t n = frames.front().size();
    // Ship i + 1 of every frame is frames[f][i]: the frame recognizer's layout (ids sorted) is the
    // frames' order, so pair (actor, target) is pair_index(n, actor − 1, target − 1) in both.
    std::mt19937_64 rng(seed);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> listed;
    auto draw = [&] {
        listed.clear();
        for (std::uint32_t target = 1; target <= n; ++target) {
            for (std::size_t k = 0; k < in_view; ++k) {
                const auto actor = static_cast<std::uint32_t>(rng() % n + 1);
                if (actor != target) listed.emplace_back(actor, target);
            }
        }
    };
    using clock = std::chrono::steady_clock;
    Measurement m;
    {
        auto core = new_core();
        kernels::RecognitionCore& held = *core;
        kernels::FrameRecognizer recognizer(models, std::move(core));
        std::vector<std::vector<kernels::AgentSample>> samples(frames.size());
        for (std::size_t f = 0; f < frames.size(); ++f) {
            for (std::size_t i = 0; i < n; ++i) {
                const kernels::pair_math::Ship& s = frames[f][i];
                samples[f].push_back(
                    {static_cast<std::uint32_t>(i + 1), {{s.x, s.y}, std::atan2(s.hx, s.hy), s.speed}});
            }
        }
        const double period = models.symbol_period_s;
        std::size_t k = 0;
        recognizer.observe(0.0, samples[0], listed);  // the first frame: the state before the first step
        auto one = [&] {
            ++k;
            draw();
            const auto t0 = clock::now();
            recognizer.observe(static_cast<double>(k) * period, samples[k % frames.size()], listed);
            const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
            return std::pair{ms, recognizer.recognitions().size()};
        };
        time_steps(one, seconds, warm_steps, 0, m);
        m.device_bytes = held.device_bytes();
        m.pairs_in_view = listed.size();
    }
    // The core alone (the frame recognizer's freed first: one core's state on the card at a time).
    auto core = new_core();
    core->resize(n);
    rng.seed(seed);
    std::vector<std::uint32_t> indices;
    std::size_t k = 0;
    auto one = [&] {
        const auto& before = frames[k % frames.size()];
        const auto& now = frames[(k + 1) % frames.size()];
        ++k;
        draw();
        indices.clear();
        for (const auto& [actor, target] : listed)
            indices.push_back(static_cast<std::uint32_t>(kernels::pair_index(n, actor - 1, target - 1)));
        const auto t0 = clock::now();
        const auto intents = core->step_listed(before, now, indices);
        const double ms = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
        return std::pair{ms, intents.size()};
    };
    Measurement alone;
    time_steps(one, seconds, warm_steps, 0, alone);
    m.core_ms_per_frame = alone.ms_per_frame;
    return m;
}

double round_to(double v, int digits) {
    const double scale = std::pow(10.0, digits);
    return std::round(v * scale) / scale;
}

int run_bench_recognize(const BenchRecognizeOptions& o) {
    logging::setup("warn");
    const std::filesystem::path models_path =
        o.models.empty() ? scenarios_dir() / "models" / "default.json" : std::filesystem::path(o.models);
    for (const std::string& backend : o.backends) {
        if (!kernels::core_kind_from_string(backend)) {
            throw ConfigError("--backends: unknown backend '" + backend + "' (expected serial, cpu or cuda)");
        }
    }
    if (o.cpu_baseline) kernels::set_cpu_build(kernels::CpuBuild::baseline);
    const ModelSet models = load_model_set(models_path);
    ModelSet serial_models = models;
    serial_models.filter.mode = FilterConfig::Mode::window;
    serial_models.filter.window_symbols = o.serial_window;
    const double range_m = models.max_range_m > 0.0 ? models.max_range_m : 6000.0;

    std::optional<kernels::CudaDeviceInfo> device;
    const bool want_cuda = std::find(o.backends.begin(), o.backends.end(), "cuda") != o.backends.end();
    std::string no_cuda;
    if (want_cuda && kernels::cuda_available(&no_cuda)) device = kernels::cuda_device_info();
    {
        nlohmann::json header = {{"models", models_path.string()},
                                 {"symbols", models.symbols()},
                                 {"hmms", models.models.size()},
                                 {"threads", kernels::cpu_threads()},
                                 {"cpu_build", kernels::to_string(kernels::cpu_build())}};
        if (device) {
            header["device"] = device->name;
            header["device_memory_gb"] = round_to(static_cast<double>(device->memory_bytes) / 1e9, 1);
            header["multiprocessors"] = device->multiprocessors;
            header["copy_gb_per_s"] = round_to(device->copy_gb_per_s, 1);
            header["pci_bus_id"] = device->pci_bus_id;
        } else if (want_cuda) {
            header["cuda"] = "unavailable: " + no_cuda;
        }
        if (o.json) {
            std::printf("%s\n", header.dump().c_str());
        } else {
            std::printf("%zu HMMs over %d symbols, %d CPU threads (%s build)%s\n", models.models.size(),
                        models.symbols(), kernels::cpu_threads(),
                        std::string(kernels::to_string(kernels::cpu_build())).c_str(),
                        device ? (", " + device->name + ", " + std::to_string(static_cast<int>(device->copy_gb_per_s)) +
                                  " GB/s device copy")
                                     .c_str()
                               : "");
            std::printf("%-7s %7s %11s %12s %12s %14s %11s %s\n", "backend", "agents", "pairs", "ms/frame", "frames/s",
                        "pairs/s", "recognized", "note");
        }
    }
    std::map<std::string, PlotSeries> series;
    std::set<std::size_t> fleets_written;  // --fleets: each size once, whatever the backends
    for (const std::string& backend : o.backends) {
        const auto kind = kernels::core_kind_from_string(backend);
        if (*kind == kernels::CoreKind::cuda && !device) {
            if (!o.json) std::printf("%-7s skipped: %s\n", backend.c_str(), no_cuda.c_str());
            continue;
        }
        const ModelSet& m = *kind == kernels::CoreKind::serial ? serial_models : models;
        auto new_core = [&] {
            auto c = kernels::make_core(*kind, m);
            if (o.cuda_chunk_pairs) c->set_chunk_pairs(*o.cuda_chunk_pairs);
            return c;
        };
        // Straight to the core: one for every size. With --in-view each size's frame recognizer owns one.
        const auto core = o.in_view > 0 ? nullptr : new_core();
        double last_ms = 0.0;
        std::size_t last_pairs = 0;
        series[backend].name = backend;
        for (std::size_t agents : o.agents) {
            const std::size_t pairs = agents < 2 ? 0 : agents * (agents - 1);
            nlohmann::json row = {
                {"backend", backend}, {"agents", agents}, {"pairs", pairs}, {"filter", filter_name(m)}};
            std::string skip;
            const double predicted_s =
                last_pairs > 0 ? last_ms / 1000.0 * static_cast<double>(pairs) / static_cast<double>(last_pairs) : 0.0;
            if (predicted_s > o.max_frame_s) {
                char why[96];
                std::snprintf(why, sizeof why, "predicted %.1f s per frame > --max-frame-s", predicted_s);
                skip = why;
            } else if (*kind != kernels::CoreKind::cuda &&
                       host_bytes_per_pair(m, *kind == kernels::CoreKind::serial) * static_cast<double>(pairs) >
                           0.7 * physical_memory_bytes()) {
                skip = "does not fit in this machine's memory";
            } else if (*kind == kernels::CoreKind::cuda &&
                       cuda_bytes(m, pairs) > 0.9 * static_cast<double>(device->memory_bytes)) {
                skip = "does not fit in the device's memory";
            }
            if (!skip.empty()) {
                row["skipped"] = skip;
                if (o.json) {
                    std::printf("%s\n", row.dump().c_str());
                } else {
                    std::printf("%-7s %7zu %11zu %12s %12s %14s %11s %s\n", backend.c_str(), agents, pairs, "-", "-",
                                "-", "-", skip.c_str());
                }
                std::fflush(stdout);
                continue;
            }
            const int window = m.filter.mode == FilterConfig::Mode::window ? m.filter.window_symbols : 0;
            const auto frames = fleet_frames(agents, range_m, o.seed);
            if (!o.fleets.empty() && fleets_written.insert(agents).second) write_fleet(o.fleets, frames);
            Measurement r;
            if (o.in_view > 0) {
                r = measure_in_view(new_core, m, frames, o.in_view, o.seconds, window + 1, o.seed);
                row["in_view"] = o.in_view;
                row["pairs_in_view"] = r.pairs_in_view;
                row["core_ms_per_frame"] = round_to(r.core_ms_per_frame, 4);
            } else {
                r = measure(*core, frames, o.seconds, window + 1, o.fleets.empty() ? 0 : kCountedSteps);
            }
            last_ms = r.ms_per_frame;
            last_pairs = pairs;
            const double fps = 1000.0 / r.ms_per_frame;
            row["ms_per_frame"] = round_to(r.ms_per_frame, 4);
            row["frames_per_s"] = round_to(fps, 1);
            row["pairs_per_s"] = std::round(static_cast<double>(pairs) * fps);
            row["recognized"] = std::round(r.recognized);
            row["frames"] = r.frames;
            row["warm_steps"] = r.warm_steps;
            if (o.in_view == 0) row["prepare_ms"] = round_to(r.prepare_ms, 3);
            row["first_step_ms"] = round_to(r.first_step_ms, 3);
            if (!o.fleets.empty()) row["recognized_by_step"] = r.recognized_by_step;
            if (*kind == kernels::CoreKind::cpu) row["threads"] = kernels::cpu_threads();
            std::string note;
            if (window > 0 && r.warm_steps < window + 1) note = "window not yet full (warm-up budget)";
            if (o.in_view > 0) {
                note += (note.empty() ? "" : "; ") + std::to_string(r.pairs_in_view) + " pairs in view, listed";
                if (*kind == kernels::CoreKind::cuda) row["device_bytes"] = r.device_bytes;
            } else if (*kind == kernels::CoreKind::cuda) {
                const double bytes = bytes_per_pair(m) * static_cast<double>(pairs) +
                                     static_cast<double>(sizeof(kernels::RecognizedPair)) * r.recognized;
                const double floor_ms = bytes / (device->copy_gb_per_s * 1e9) * 1000.0;
                if (o.cuda_chunk_pairs) row["chunk_pairs"] = *o.cuda_chunk_pairs;
                row["device_bytes"] = r.device_bytes;
                row["bytes_per_frame"] = std::round(bytes);
                row["floor_ms"] = round_to(floor_ms, 4);
                row["of_floor"] = round_to(r.ms_per_frame / floor_ms, 2);
                char buf[96];
                std::snprintf(buf, sizeof buf, "%.2f× the floor, %.0f MB on the device", r.ms_per_frame / floor_ms,
                              static_cast<double>(r.device_bytes) / 1e6);
                note = buf;
            }
            if (o.json) {
                std::printf("%s\n", row.dump().c_str());
            } else {
                std::printf("%-7s %7zu %11zu %12.4f %12.1f %14.4g %11.0f %s\n", backend.c_str(), agents, pairs,
                            r.ms_per_frame, fps, static_cast<double>(pairs) * fps, r.recognized, note.c_str());
            }
            std::fflush(stdout);
            series[backend].points.emplace_back(static_cast<double>(agents), fps);
        }
    }
    if (!o.plot.empty()) {
        LinePlot plot;
        plot.title = "One recognition frame, every ordered pair (thesis Figure 4.3)";
        plot.x_label = "ships";
        plot.y_label = "frames per second";
        plot.log_x = true;
        plot.log_y = true;
        for (const std::string& backend : o.backends) {
            if (series.count(backend) && !series[backend].points.empty()) plot.series.push_back(series[backend]);
        }
        plot.y_marks = {{"30 frames/s", 30.0}};
        write_svg(plot, o.plot);
    }
    return 0;
}

}  // namespace

void add_bench_recognize_command(CLI::App& bench) {
    auto o = std::make_shared<BenchRecognizeOptions>();
    auto* cmd = bench.add_subcommand(
        "recognize", "frames per second of one recognition frame (all ordered pairs) per backend and fleet size");
    cmd->add_option("--backends", o->backends, "serial, cpu, cuda")->delimiter(',')->capture_default_str();
    cmd->add_option("--agents", o->agents, "fleet sizes")
        ->check(navint::cli::fleet_size)
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--models", o->models, "model file (default: scenarios/models/default.json)");
    cmd->add_option("--seconds", o->seconds, "wall time per measurement")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_option("--max-frame-s", o->max_frame_s, "skip sizes predicted to take longer per frame")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_option("--serial-window", o->serial_window, "window of the serial baseline, in symbols")
        ->check(navint::cli::positive)
        ->capture_default_str();
    cmd->add_option("--seed", o->seed, "seed of the generated fleets")->capture_default_str();
    cmd->add_option("--cuda-chunk-pairs", o->cuda_chunk_pairs,
                    "cuda: a frame of at least twice this many pairs runs in chunks of at least this many, each "
                    "chunk's intentions crossing to the host while the next computes (0: one piece; default 4194304)");
    cmd->add_flag("--cpu-baseline", o->cpu_baseline,
                  "cpu: the hot loop's baseline x86-64 build instead of the x86-64-v3 one (AVX2, FMA, F16C) the "
                  "processor has (the same results, bit for bit)");
    cmd->add_option("--in-view", o->in_view,
                    "recognize as the recognizer service does with local views: through the frame recognizer, each "
                    "step given the list of pairs in view, every ship seen by this many others drawn at random each "
                    "step (the list made into the pairs observed is timed with the step), then the core's step "
                    "alone over the same lists (core_ms_per_frame; 0: every pair, straight to the core)")
        ->capture_default_str();
    cmd->add_flag("--json", o->json, "one JSON object per line (the first describes the machine)");
    cmd->add_option("--plot", o->plot, "write frames/s against ships as an SVG plot");
    cmd->add_option("--fleets", o->fleets,
                    "write each size's frames to DIR/fleet_N.f64 and report the pairs recognized at each of the "
                    "first 64 steps (what tools/torch_peer.py --fleets reads and checks)");
    cmd->callback([o] {
        command_result() = app::guarded_main("navint bench recognize", [&] { return run_bench_recognize(*o); });
    });
}

}  // namespace navint::tools
