#pragma once
// Actor flags for the recognition cores' shard tests: what FrameRecognizer hands a core
// (RecognitionCore::set_actors) for one shard of several, over a layout of `agents` ships; and a
// mask's pairs as the list that local views give (RecognitionCore::step_listed).

#include "navint/kernels/recognizer.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace navint::test_support {

/// 1 for the ships of shard `index` of `count` (layout position ≡ index mod count), 0 for the rest.
inline std::vector<std::uint8_t> shard_actors(std::size_t agents, std::size_t index, std::size_t count) {
    std::vector<std::uint8_t> actors(agents);
    for (std::size_t i = 0; i < agents; ++i) actors[i] = i % count == index ? 1 : 0;
    return actors;
}

/// The actor flags the shard tests move their cores through, at step `step` (nullopt: no change):
/// shard 1 of 4 from the start, shard 2 from step 12 (the first's rows have histories and stay
/// held), every actor (no flags) from step 24.
inline std::optional<std::vector<std::uint8_t>> shard_change_at(int step, std::size_t agents) {
    if (step == 0) return shard_actors(agents, 1, 4);
    if (step == 12) return shard_actors(agents, 2, 4);
    if (step == 24) return std::vector<std::uint8_t>{};
    return std::nullopt;
}

/// The model of every pair's result (all_results()), to compare what a core holds before and
/// after a change of its actors.
inline std::vector<int> models_of(const std::vector<kernels::PairIntent>& all) {
    std::vector<int> out;
    out.reserve(all.size());
    for (const kernels::PairIntent& r : all) out.push_back(r.model);
    return out;
}

/// The pairs a mask observes as a list for RecognitionCore::step_listed: in reverse pair order,
/// every fourth one twice (a list need be neither sorted nor free of repeats).
inline std::vector<std::uint32_t> listed_pairs(const std::vector<std::uint8_t>& mask) {
    std::vector<std::uint32_t> list;
    for (std::size_t p = mask.size(); p-- > 0;) {
        if (mask[p] == 0) continue;
        list.push_back(static_cast<std::uint32_t>(p));
        if (p % 4 == 0) list.push_back(static_cast<std::uint32_t>(p));
    }
    return list;
}

}  // namespace navint::test_support
