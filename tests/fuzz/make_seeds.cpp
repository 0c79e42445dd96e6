// Writes fuzz_samples' seed corpus: one small valid serialized sample of each navint topic type,
// prefixed with the byte that makes fuzz_samples pick that type. Run once when a type changes:
//   build-fuzz/bin/navint_make_fuzz_seeds tests/fuzz/corpus/fuzz_samples

#include "navint/dds/sample_json.hpp"

#include "alertsPubSubTypes.h"
#include "controlPubSubTypes.h"
#include "intentPubSubTypes.h"
#include "visibilityPubSubTypes.h"
#include "worldPubSubTypes.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

template <class Support, class Sample>
void write(const std::filesystem::path& dir, const std::string& type, Sample sample) {
    const auto names = navint::dds::navint_type_names();
    const auto index = static_cast<std::size_t>(std::find(names.begin(), names.end(), type) - names.begin());
    if (index == names.size()) throw std::runtime_error("not a navint type: " + type);
    Support support;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(support.getSerializedSizeProvider(&sample)());
    if (!support.serialize(&sample, &payload)) throw std::runtime_error("cannot serialize " + type);
    std::ofstream out(dir / (type.substr(type.rfind(':') + 1) + ".bin"), std::ios::binary);
    const char selector = static_cast<char>(index);
    out.write(&selector, 1);
    out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    namespace msg = navint::msg;
    msg::WorldState state;
    state.frame(7);
    state.sim_time_s(0.2);
    state.lockstep(true);
    for (std::uint32_t id = 1; id <= 3; ++id) {
        msg::AgentState a;
        a.id(id);
        a.x_m(100.0 * id);
        a.y_m(-50.0);
        a.heading_rad(1.0);
        a.speed_mps(4.0);
        state.agents().push_back(a);
    }
    write<msg::WorldStatePubSubType>(dir, "navint::msg::WorldState", state);
    msg::Views views;
    views.frame(7);
    msg::ObserverView v;
    v.observer(1);
    msg::Contact c;
    c.id(2);
    c.range_m(120.0F);
    c.bearing_rad(1.5F);
    v.visible().push_back(c);
    msg::LostContact l;
    l.id(3);
    l.projection_in_view(true);
    v.lost().push_back(l);
    views.views().push_back(v);
    write<msg::ViewsPubSubType>(dir, "navint::msg::Views", views);
    msg::LowLevelIntents low;
    low.frame(60);
    low.shard_count(1);
    msg::PairIntent p;
    p.actor(2);
    p.target(1);
    p.intention(msg::INTENT_APPROACH);
    p.confidence(0.9F);
    p.log_likelihood({-1.0F, -2.0F, -3.0F, -4.0F, -5.0F});
    low.pairs().push_back(p);
    write<msg::LowLevelIntentsPubSubType>(dir, "navint::msg::LowLevelIntents", low);
    msg::AgentInfoList agents;
    msg::AgentInfo info;
    info.id(1);
    info.name("NV Guardian");
    agents.agents().push_back(info);
    write<msg::AgentInfoListPubSubType>(dir, "navint::msg::AgentInfoList", agents);
    msg::Alert alert;
    alert.subject(2);
    alert.other(1);
    alert.text("Skiff within 80 m of NV Guardian");
    alert.members({2, 1});
    write<msg::AlertPubSubType>(dir, "navint::msg::Alert", alert);
    msg::FrameAck ack;
    ack.service("recognizer 0/2");
    ack.frame(7);
    ack.intents_frame(6);
    write<msg::FrameAckPubSubType>(dir, "navint::msg::FrameAck", ack);
    return 0;
}
