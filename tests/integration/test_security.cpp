// DDS-Security with the files deploy/security/make_certs.sh makes: secured participants of one CA
// talk (authenticated, access-controlled, encrypted); a participant without a certificate, or with
// one from another CA, matches nothing; a service writing a topic its permissions do not grant gets
// a clear error. Skipped where the openssl command is missing.

#include "dds_test.hpp"
#include "navint/common/model.hpp"
#include "navint/common/scenario.hpp"
#include "navint/controller/controller_service.hpp"
#include "navint/dds/participant.hpp"
#include "navint/planner/planner_service.hpp"
#include "navint/recognizer/recognizer_service.hpp"
#include "navint/simulator/simulator_service.hpp"
#include "navint/visibility/visibility_service.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

using namespace std::chrono_literals;

namespace navint {
namespace {

const std::filesystem::path kMakeCerts = std::filesystem::path(NAVINT_DEPLOY_DIR) / "security" / "make_certs.sh";

class Security : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (std::system("command -v openssl > /dev/null") != 0) return;
        root_ = std::filesystem::temp_directory_path() / ("navint_security_" + std::to_string(::getpid()));
        for (const auto& [dir, ca] : {std::pair("ours", "navint CA"), std::pair("theirs", "another CA")}) {
            const std::string cmd =
                kMakeCerts.string() + " " + (root_ / dir).string() + " --ca-name '" + ca + "' > /dev/null";
            made_ = std::system(cmd.c_str()) == 0;
            if (!made_) return;
        }
    }
    static void TearDownTestSuite() {
        if (!root_.empty()) std::filesystem::remove_all(root_);
    }
    void SetUp() override {
        if (!made_) GTEST_SKIP() << "no openssl command: DDS-Security's certificates cannot be made here";
        static int counter = 0;
        domain_ = test::private_domain();
        prefix_ = "sec" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "/";
    }

    /// A participant with the identity of `role` from the CA directory `ca` ("" for no security).
    dds::ParticipantOptions options(const std::string& role, const std::string& ca = "ours") const {
        dds::ParticipantOptions o;
        o.domain_id = domain_;
        o.loopback_only = true;
        o.topic_prefix = prefix_;
        o.name = "navint-" + role;
        o.security_dir = ca.empty() ? std::string() : (root_ / ca).string();
        return o;
    }

    static inline std::filesystem::path root_;
    static inline bool made_ = false;
    int domain_ = 0;
    std::string prefix_;
};

}  // namespace

TEST_F(Security, ParticipantsOfOneCaTalk) {
    dds::Participant simulator(options("simulator"));
    dds::Participant viewer(options("viewer"));
    std::mutex mutex;
    std::uint64_t last_frame = 0;
    auto reader = viewer.reader(dds::topics::world_state, [&](const msg::WorldState& s) {
        std::lock_guard lock(mutex);
        last_frame = s.frame();
    });
    auto writer = simulator.writer(dds::topics::world_state);
    ASSERT_TRUE(writer.wait_for_matched(1, 20s)) << "authentication or access control refused one of them";
    msg::WorldState s;
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    for (std::uint64_t f = 1; std::chrono::steady_clock::now() < deadline; ++f) {
        s.frame(f);
        writer.write(s);
        std::this_thread::sleep_for(10ms);
        std::lock_guard lock(mutex);
        if (last_frame > 0) break;
    }
    std::lock_guard lock(mutex);
    EXPECT_GT(last_frame, 0U) << "matched, but no sample arrived";
}

TEST_F(Security, AParticipantWithoutACertificateOrFromAnotherCaMatchesNothing) {
    dds::Participant simulator(options("simulator"));
    auto writer = simulator.writer(dds::topics::world_state);
    dds::Participant plain(options("viewer", ""));
    auto plain_reader = plain.reader(dds::topics::world_state);
    dds::Participant stranger(options("viewer", "theirs"));
    auto stranger_reader = stranger.reader(dds::topics::world_state);
    // The check can fail: a secured viewer of the same CA, made last, does match.
    dds::Participant viewer(options("viewer"));
    auto reader = viewer.reader(dds::topics::world_state);
    ASSERT_TRUE(reader.wait_for_matched(1, 20s));
    EXPECT_FALSE(plain_reader.wait_for_matched(1, 3s)) << "an unauthenticated participant matched";
    EXPECT_FALSE(stranger_reader.wait_for_matched(1, 1s)) << "a participant of another CA matched";
    EXPECT_FALSE(writer.wait_for_matched(2, 1s)) << "the writer matched more than the one secured reader";
}

TEST_F(Security, WritingATopicThePermissionsDoNotGrantIsAClearError) {
    dds::Participant recognizer(options("recognizer"));
    EXPECT_NO_THROW(recognizer.writer(dds::topics::intent_low));
    try {
        recognizer.writer(dds::topics::world_state);
        FAIL() << "the recognizer was allowed to publish the world state";
    } catch (const dds::DdsError& e) {
        EXPECT_NE(std::string(e.what()).find("do not let this participant publish it"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("recognizer/permissions.p7s"), std::string::npos) << e.what();
    }
}

// Each service's own writers are granted by its role's permissions (the controller's truth labels
// were not, and the secured compose demo's controller stopped at start).
TEST_F(Security, EveryServiceStartsUnderItsOwnRole) {
    const std::filesystem::path scenarios(NAVINT_SCENARIOS_DIR);
    const Scenario harbour = load_scenario(scenarios / "harbour.json");
    dds::Participant simulator_p(options("simulator"));
    dds::Participant controller_p(options("controller"));
    dds::Participant visibility_p(options("visibility"));
    dds::Participant recognizer_p(options("recognizer"));
    dds::Participant planner_p(options("planner"));
    try {
        sim::SimulatorService simulator(simulator_p, harbour, {});
        controller::ControllerService controller(controller_p, harbour);
        controller.start();
        visibility::VisibilityService visibility(visibility_p);
        visibility.start();
        recognizer::RecognizerOptions ro;
        ro.backend = "cpu";
        recognizer::RecognizerService recognizer(recognizer_p, load_model_set(scenarios / "models" / "default.json"),
                                                 ro);
        recognizer.start();
        planner::PlannerService planner(planner_p, planner::load_networks(scenarios / "networks"));
        planner.start();
    } catch (const std::exception& e) {
        FAIL() << e.what();
    }
}

TEST_F(Security, AMissingIdentityNamesTheFile) {
    auto o = options("nobody");
    try {
        dds::Participant p(o);
        FAIL() << "a participant without identity files was made";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("nobody/cert.pem is missing"), std::string::npos) << e.what();
    }
}

}  // namespace navint
