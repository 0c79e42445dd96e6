// libFuzzer targets for navint's file loaders: scenario, model set and plan network files. Any
// bytes must either load or be refused with navint::Error (a message naming the file, the field and
// the problem); anything else — a crash, a sanitizer report, another exception escaping — is a
// finding. One source, three targets (NAVINT_FUZZ_TARGET picks the loader).

#include "navint/common/error.hpp"
#include "navint/common/json_reader.hpp"
#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/planner/activation.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace {

void load(const nlohmann::json& document) {
#if NAVINT_FUZZ_TARGET == 1
    static_cast<void>(navint::scenario_from_json(document, "fuzz.json"));
#elif NAVINT_FUZZ_TARGET == 2
    static_cast<void>(navint::model_set_from_json(document, "fuzz.json"));
#elif NAVINT_FUZZ_TARGET == 3
    static_cast<void>(navint::planner::network_from_json(document, "fuzz.json"));
#else
#error "NAVINT_FUZZ_TARGET: 1 scenario, 2 model set, 3 network"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        load(navint::parse_json_text(text, "fuzz.json"));
    } catch (const navint::Error&) {
        // Refused with a message: what bad input must get.
    }
    return 0;
}
