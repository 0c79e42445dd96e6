#include "dds_cli.hpp"

#include "navint/common/cli.hpp"
#include "navint/common/error.hpp"
#include "navint/dds/qos.hpp"

#include <fnmatch.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <utility>

namespace navint::tools {

void add_connection_options(CLI::App* cmd, ConnectionCli& c) {
    cmd->add_option("--domain", c.domain, "DDS domain (default: $NAVINT_DOMAIN or 0)")->check(CLI::Range(0, 232));
    cmd->add_flag("--loopback", c.loopback, "loopback only: UDP on 127.0.0.1 and shared memory (as navint's tests)");
    navint::cli::add_profiles_option(*cmd, c.profiles);
    cmd->add_option("--discovery-server", c.discovery_server,
                    "discover through these servers (ADDRESS:PORT;…, as a super client that learns every endpoint; "
                    "default: $NAVINT_DISCOVERY_SERVER or $ROS_DISCOVERY_SERVER, else multicast)");
    cmd->add_option("--secure", c.secure,
                    "DDS-Security on, with the files deploy/security/make_certs.sh made here (role 'viewer'; "
                    "default: $NAVINT_SECURITY_DIR, else off)")
        ->check(CLI::ExistingDirectory);
}

RenewingSpy::RenewingSpy(dds::ParticipantOptions options, double renew_s, std::string tool)
    : options_(std::move(options)),
      renew_s_(renew_s),
      tool_(std::move(tool)),
      spy_(std::make_unique<dds::Spy>(options_)),
      since_(std::chrono::steady_clock::now()) {}

bool RenewingSpy::renew_if_stalled(const std::string& wanted) {
    const auto now = std::chrono::steady_clock::now();
    if (renew_s_ <= 0 || now - since_ < std::chrono::duration<double>(renew_s_)) return false;
    since_ = now;
    const std::size_t met = spy_->participants().size();
    if (met == 0) return false;  // nobody there: a new participant would find no more
    spdlog::warn("{}: no writer of {} in {:g} s though it met {} participant{}: starting over as a new participant",
                 tool_, wanted, renew_s_, met, met == 1 ? "" : "s");
    spy_.reset();
    spy_ = std::make_unique<dds::Spy>(options_);
    ++renewals_;
    return true;
}

void add_renew_option(CLI::App* cmd, double& renew_s, const std::string& what) {
    cmd->add_option("--renew", renew_s,
                    "seconds with participants met but no writer of " + what +
                        ", after which it starts over as a new participant (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
}

dds::ParticipantOptions participant_options(const ConnectionCli& c, const std::string& name) {
    dds::ParticipantOptions o;
    o.name = name;
    o.domain_id = c.domain;
    o.loopback_only = c.loopback;
    o.profiles_file = c.profiles;
    if (!c.discovery_server.empty()) o.discovery_servers = c.discovery_server;
    // The tools watch the whole domain: through a discovery server they must hear of every endpoint.
    o.super_client = true;
    if (!c.secure.empty()) o.security_dir = c.secure;
    // Watching needs only the viewer's read permissions (replay, which writes, asks for more).
    o.security_role = "viewer";
    return o;
}

bool topic_matches(const std::string& pattern, const std::string& topic) {
    return fnmatch(pattern.c_str(), topic.c_str(), 0) == 0;
}

bool matches_any(const std::vector<std::string>& patterns, const std::string& topic) {
    return std::any_of(patterns.begin(), patterns.end(), [&](const std::string& p) { return topic_matches(p, topic); });
}

std::string recorded_type(const mcap::Contents& file, const mcap::Channel& channel) {
    if (const auto t = channel.metadata.find("dds_type"); t != channel.metadata.end()) return t->second;
    if (channel.schema_id != 0) return file.schemas.at(channel.schema_id).name;
    return {};
}

double recorded_deadline_s(const std::string& file_name, const mcap::Channel& channel) {
    const auto it = channel.metadata.find("deadline_s");
    if (it == channel.metadata.end()) {
        const auto* profile = dds::profile_of_topic(channel.topic);
        return profile != nullptr ? profile->deadline_ms / 1000.0 : 0.0;
    }
    double seconds = -1;
    const auto& text = it->second;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), seconds);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(seconds) || seconds < 0) {
        throw FileError(file_name, "channel " + std::to_string(channel.id) + " (" + channel.topic + ")",
                        "metadata deadline_s '" + text + "' is not a duration in seconds");
    }
    return seconds;
}

std::vector<const mcap::Message*> in_log_order(const mcap::Contents& file,
                                               const std::function<bool(const mcap::Channel&)>& wanted) {
    std::vector<const mcap::Message*> order;
    for (const auto& m : file.messages) {
        if (!wanted || wanted(file.channels.at(m.channel_id))) order.push_back(&m);
    }
    std::stable_sort(order.begin(), order.end(),
                     [](const auto* a, const auto* b) { return a->log_time_ns < b->log_time_ns; });
    return order;
}

}  // namespace navint::tools
