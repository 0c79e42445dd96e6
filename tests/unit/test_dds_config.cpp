#include "navint/common/error.hpp"
#include "navint/dds/participant.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace {

class DomainEnv : public ::testing::Test {
protected:
    void TearDown() override { unsetenv("NAVINT_DOMAIN"); }
};

}  // namespace

TEST_F(DomainEnv, DefaultsToZero) {
    unsetenv("NAVINT_DOMAIN");
    EXPECT_EQ(navint::dds::domain_from_env(), 0);
}

TEST_F(DomainEnv, ReadsTheVariable) {
    setenv("NAVINT_DOMAIN", "42", 1);
    EXPECT_EQ(navint::dds::domain_from_env(), 42);
}

TEST_F(DomainEnv, RefusesBadValues) {
    for (const char* bad : {"abc", "-1", "233", "4x", " 7"}) {
        setenv("NAVINT_DOMAIN", bad, 1);
        try {
            navint::dds::domain_from_env();
            ADD_FAILURE() << "accepted NAVINT_DOMAIN=" << bad;
        } catch (const navint::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("NAVINT_DOMAIN"), std::string::npos);
        }
    }
}

TEST(QosProfiles, MatchTheTopicTable) {
    using namespace navint::dds;
    EXPECT_TRUE(profiles::world_map.transient_local);
    EXPECT_TRUE(profiles::world_agents.transient_local);
    EXPECT_FALSE(profiles::world_state.transient_local);
    EXPECT_EQ(profiles::world_state.depth, 1);
    for (const QosProfile& p : all_profiles()) {
        const auto w = writer_qos(p);
        const auto r = reader_qos(p);
        EXPECT_EQ(w.history().kind, eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS) << p.name;
        EXPECT_EQ(w.history().depth, p.depth) << p.name;
        EXPECT_EQ(r.resource_limits().max_instances, p.max_instances) << p.name;
    }
    // Keyed topics must hold far more than Fast DDS 2.9's default of 10 instances.
    EXPECT_GE(writer_qos(profiles::control_commands).resource_limits().max_instances, 10000);
    EXPECT_GE(reader_qos(profiles::intent_low).resource_limits().max_instances, 64);
}
