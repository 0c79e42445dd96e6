// libFuzzer target for samples arriving over DDS: any bytes, as the serialized sample of any of
// navint's topic types (the first byte picks the type), go through the path that foreign bytes take
// in navint — decode_json (navint spy echo, mcap cat, the live map from a recording) and its JSON
// text — and, for world states, the decoding and validation every frame consumer applies
// (dds::SafeType, dds::valid_frame). Bytes must decode or be refused; nothing may crash or throw.

#include "navint/dds/frame_worker.hpp"
#include "navint/dds/safe_type.hpp"
#include "navint/dds/sample_json.hpp"

#include "worldPubSubTypes.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::vector<std::string> types = navint::dds::navint_type_names();
    if (size < 1) return 0;
    const std::string& type = types[data[0] % types.size()];
    const std::span<const std::uint8_t> cdr(data + 1, size - 1);
    if (const auto decoded = navint::dds::decode_json(type, cdr)) {
        // What spy echo prints: must not throw on any decoded string (e.g. bytes that are not UTF-8).
        static_cast<void>(decoded->dump());
    }
    if (type == "navint::msg::WorldState") {
        navint::dds::SafeType<navint::msg::WorldStatePubSubType> support;  // as every reader decodes
        eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(cdr.size()));
        if (!cdr.empty()) std::memcpy(payload.data, cdr.data(), cdr.size());
        payload.length = static_cast<std::uint32_t>(cdr.size());
        navint::msg::WorldState state;
        if (support.deserialize(&payload, &state)) static_cast<void>(navint::dds::valid_frame(state));
    }
    return 0;
}
