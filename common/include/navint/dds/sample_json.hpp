#pragma once
// navint's DDS samples as JSON (what `navint spy echo` prints, what the viewer and the recorder's
// readers use): one function per topic type, and a decoder from a raw CDR payload by type name.

#include "navint/dds/topics.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace navint::dds {

nlohmann::json to_json(const msg::WorldMap& m);
nlohmann::json to_json(const msg::AgentInfoList& m);
nlohmann::json to_json(const msg::WorldState& m);
nlohmann::json to_json(const msg::Views& m);
nlohmann::json to_json(const msg::LowLevelIntents& m);
nlohmann::json to_json(const msg::HighLevelIntents& m);
nlohmann::json to_json(const msg::Alert& m);
nlohmann::json to_json(const msg::GroundTruth& m);
nlohmann::json to_json(const msg::Command& m);
nlohmann::json to_json(const msg::FrameAck& m);

/// The type names of navint's topic types ("navint::msg::WorldState", ...).
std::vector<std::string> navint_type_names();
bool is_navint_type(const std::string& type_name);

/// Decodes a serialized sample (CDR with its 4-byte encapsulation header, as on the wire) of one of
/// navint's types; nullopt for other types, or bytes that do not decode.
std::optional<nlohmann::json> decode_json(const std::string& type_name, std::span<const std::uint8_t> cdr);

/// A navint type's definition as self-contained OMG IDL (the IDL file that defines it, with what it
/// includes inlined), for MCAP schemas; empty for other types.
std::string idl_schema(const std::string& type_name);

/// For keyed navint types, the instance key of a serialized sample (16 bytes, as Fast DDS computes it);
/// false for other types or bytes that do not decode.
bool instance_key(const std::string& type_name, std::span<const std::uint8_t> cdr, std::uint8_t (&key)[16]);

}  // namespace navint::dds
