// navint spy's pieces without a network: samples to JSON and back from raw CDR, the --field/--filter
// language, QoS mismatches between endpoints.

#include "navint/common/error.hpp"
#include "navint/dds/sample_json.hpp"
#include "navint/dds/spy.hpp"
#include "spy_filter.hpp"

#include <gtest/gtest.h>

using namespace navint;
using namespace navint::tools;

namespace {

template <class Sample, class TypeSupport>
std::vector<std::uint8_t> serialize(Sample& s) {
    TypeSupport type;
    eprosima::fastrtps::rtps::SerializedPayload_t p(type.getSerializedSizeProvider(&s)());
    EXPECT_TRUE(type.serialize(&s, &p));
    return {p.data, p.data + p.length};
}

}  // namespace

TEST(SampleJson, AWorldStateDecodesFromItsWireBytes) {
    msg::WorldState s;
    s.frame(42);
    s.sim_time_s(1.4);
    msg::AgentState a;
    a.id(7);
    a.x_m(10.5);
    a.speed_mps(3.0);
    s.agents().push_back(a);
    const auto bytes = serialize<msg::WorldState, msg::WorldStatePubSubType>(s);
    const auto j = navint::dds::decode_json("navint::msg::WorldState", bytes);
    ASSERT_TRUE(j.has_value());
    EXPECT_EQ((*j)["frame"], 42);
    EXPECT_DOUBLE_EQ((*j)["sim_time_s"].template get<double>(), 1.4);
    EXPECT_EQ((*j)["agents"][0]["id"], 7);
    EXPECT_DOUBLE_EQ((*j)["agents"][0]["x_m"].template get<double>(), 10.5);
    // Not a navint type, truncated bytes: no JSON, no crash.
    EXPECT_FALSE(navint::dds::decode_json("acme::Ping", bytes).has_value());
    EXPECT_FALSE(navint::dds::decode_json("navint::msg::WorldState", std::span(bytes).first(6)).has_value());
    EXPECT_FALSE(navint::dds::decode_json("navint::msg::WorldState", {}).has_value());
}

TEST(SampleJson, StringsThatAreNotUtf8BecomeReplacementCharacters) {
    // A foreign writer's name in Latin-1, a lone continuation byte, a truncated sequence, an
    // overlong slash: the JSON (what spy echo prints) stays valid, valid text stays as it was.
    msg::AgentInfoList list;
    msg::AgentInfo a;
    a.id(1);
    a.name(
        std::string("K\xF8"
                    "benhavn \x80 \xE2\x82 \xC0\xAF \xE2\x82\xAC ok"));
    list.agents().push_back(a);
    const auto bytes = serialize<msg::AgentInfoList, msg::AgentInfoListPubSubType>(list);
    const auto j = navint::dds::decode_json("navint::msg::AgentInfoList", bytes);
    ASSERT_TRUE(j.has_value());
    std::string text;
    ASSERT_NO_THROW(text = j->dump());
    EXPECT_EQ((*j)["agents"][0]["name"], "K\uFFFDbenhavn \uFFFD \uFFFD\uFFFD \uFFFD\uFFFD \u20AC ok");
}

TEST(SampleJson, EveryTopicTypeDecodesAndKeyedOnesHaveTheirKey) {
    EXPECT_EQ(navint::dds::navint_type_names().size(), 10U);
    msg::Command c;
    c.agent(12);
    c.source("test");
    const auto bytes = serialize<msg::Command, msg::CommandPubSubType>(c);
    const auto j = navint::dds::decode_json("navint::msg::Command", bytes);
    ASSERT_TRUE(j.has_value());
    EXPECT_EQ((*j)["agent"], 12);
    std::uint8_t k1[16], k2[16];
    // Commands are one stream, not keyed (README, "Topics"); acknowledgements are keyed by service.
    EXPECT_FALSE(navint::dds::instance_key("navint::msg::Command", bytes, k1));
    msg::FrameAck planner;
    planner.service("planner");
    msg::FrameAck shard;
    shard.service("recognizer 1/2");
    ASSERT_TRUE(navint::dds::instance_key("navint::msg::FrameAck",
                                          serialize<msg::FrameAck, msg::FrameAckPubSubType>(planner), k1));
    ASSERT_TRUE(navint::dds::instance_key("navint::msg::FrameAck",
                                          serialize<msg::FrameAck, msg::FrameAckPubSubType>(shard), k2));
    EXPECT_NE(std::memcmp(k1, k2, 16), 0) << "two services, one key";
    msg::Alert alert;
    alert.kind(msg::ALERT_HIDING);
    EXPECT_EQ(navint::dds::to_json(alert)["kind"], "hiding");
    msg::FrameAck ack;
    ack.service("recognizer 1/2");
    ack.frame(41);
    ack.intents_frame(-1);
    const auto a =
        navint::dds::decode_json("navint::msg::FrameAck", serialize<msg::FrameAck, msg::FrameAckPubSubType>(ack));
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(*a, nlohmann::json::parse(R"({"service": "recognizer 1/2", "frame": 41})"))
        << "no intentions: no intents_frame";
}

TEST(SpyPath, SelectsFieldsAndEveryElementWithAStar) {
    const nlohmann::json s =
        nlohmann::json::parse(R"({"frame": 3, "agents": [{"id": 1, "v": 2.5}, {"id": 2, "v": 7}]})");
    EXPECT_EQ(SpyPath::parse("frame").select(s), 3);
    EXPECT_EQ(SpyPath::parse("agents.1.id").select(s), 2);
    EXPECT_EQ(SpyPath::parse("agents.*.v").select(s), nlohmann::json::parse("[2.5, 7]"));
    EXPECT_TRUE(SpyPath::parse("agents.9.id").select(s).is_null());
    EXPECT_TRUE(SpyPath::parse("nothing.here").select(s).is_null());
    EXPECT_THROW(SpyPath::parse("agents..id"), ConfigError);
}

TEST(SpyFilter, ComparesAnySelectedValue) {
    const nlohmann::json s =
        nlohmann::json::parse(R"({"kind": "hiding", "agents": [{"v": 2.5}, {"v": 7}], "active": true})");
    EXPECT_TRUE(SpyFilter::parse("").accepts(s));
    EXPECT_TRUE(SpyFilter::parse("agents.*.v>5").accepts(s));
    EXPECT_FALSE(SpyFilter::parse("agents.*.v>7").accepts(s));
    EXPECT_TRUE(SpyFilter::parse("agents.*.v >= 7").accepts(s));
    EXPECT_TRUE(SpyFilter::parse("kind==hiding").accepts(s));
    EXPECT_TRUE(SpyFilter::parse("kind == 'hiding'").accepts(s));
    EXPECT_FALSE(SpyFilter::parse("kind!=hiding").accepts(s));
    EXPECT_TRUE(SpyFilter::parse("active==true").accepts(s));
    EXPECT_FALSE(SpyFilter::parse("missing==1").accepts(s));
    EXPECT_THROW(SpyFilter::parse("kind~hiding"), ConfigError);
    EXPECT_THROW(SpyFilter::parse("==3"), ConfigError);
    EXPECT_THROW(SpyFilter::parse("kind<hiding"), ConfigError);
}

TEST(QosMismatches, FlagsWhatKeepsEndpointsApart) {
    auto endpoint = [](bool writer, std::string guid, bool reliable, std::string durability, std::string type) {
        navint::dds::DiscoveredEndpoint e;
        e.writer = writer;
        e.guid = std::move(guid);
        e.topic = "t";
        e.type = std::move(type);
        e.qos.reliable = reliable;
        e.qos.durability = std::move(durability);
        return e;
    };
    const auto ok = navint::dds::qos_mismatches(
        {endpoint(true, "w", true, "transient_local", "T"), endpoint(false, "r", false, "volatile", "T")});
    EXPECT_TRUE(ok.empty()) << "a best-effort volatile reader matches anything";
    const auto bad = navint::dds::qos_mismatches(
        {endpoint(true, "w", false, "volatile", "T"), endpoint(false, "r", true, "transient_local", "U")});
    ASSERT_EQ(bad.size(), 3U);
    EXPECT_NE(bad[0].problem.find("type names differ"), std::string::npos);
    EXPECT_NE(bad[1].problem.find("reliable reader, best-effort writer"), std::string::npos);
    EXPECT_NE(bad[2].problem.find("durability"), std::string::npos);
}
