#pragma once
// What the DDS tools (spy, record, replay, view) share: the options that say where to connect, topic
// wildcards, and how a recording names each channel's DDS type and orders its messages.

#include "navint/common/mcap.hpp"
#include "navint/dds/participant.hpp"
#include "navint/dds/spy.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace navint::tools {

struct ConnectionCli {
    std::optional<int> domain;
    bool loopback = false;
    std::string profiles;
    std::string discovery_server;
    std::string secure;
};

/// --domain, --loopback, --profiles, --discovery-server, --secure.
void add_connection_options(CLI::App* cmd, ConnectionCli& c);
dds::ParticipantOptions participant_options(const ConnectionCli& c, const std::string& name);

/// A spy participant (dds::Spy) started over when it has met participants but found no writer of
/// what it looks for in `renew_s` seconds (0: never): Fast DDS 2.9.1 with DDS-Security now and then
/// never tells a participant the endpoints of one it has authenticated with, and a new participant
/// learns them at once (deploy/README.md, "Known, secured"). Callers renew only while they have
/// subscribed to nothing, so nothing is lost.
class RenewingSpy {
public:
    /// `tool` names the caller in the warning ("navint spy").
    RenewingSpy(dds::ParticipantOptions options, double renew_s, std::string tool);
    dds::Spy& operator*() const { return *spy_; }
    dds::Spy* operator->() const { return spy_.get(); }
    int renewals() const { return renewals_; }
    /// Called while no writer of `wanted` has been found; true when the spy started over.
    bool renew_if_stalled(const std::string& wanted);

private:
    dds::ParticipantOptions options_;
    double renew_s_;
    std::string tool_;
    std::unique_ptr<dds::Spy> spy_;
    std::chrono::steady_clock::time_point since_;
    int renewals_ = 0;
};

/// --renew: RenewingSpy's seconds, for a command that waits for the writers of `what`.
void add_renew_option(CLI::App* cmd, double& renew_s, const std::string& what);

/// Shell-style wildcards ("navint/intent/*").
bool topic_matches(const std::string& pattern, const std::string& topic);
bool matches_any(const std::vector<std::string>& patterns, const std::string& topic);

/// The DDS type name of a recorded channel: its "dds_type" metadata (navint record writes it), else
/// its schema's name, else empty.
std::string recorded_type(const mcap::Contents& file, const mcap::Channel& channel);

/// The DDS deadline (seconds, 0: none) a replayed channel's writer offers: its "deadline_s"
/// metadata, else (recordings made before navint recorded it) navint's profile for the topic.
/// Throws FileError naming `file_name` and the channel for a value that is not a duration.
double recorded_deadline_s(const std::string& file_name, const mcap::Channel& channel);

/// The messages of the channels `wanted` accepts (all when empty), in log-time order.
std::vector<const mcap::Message*> in_log_order(const mcap::Contents& file,
                                               const std::function<bool(const mcap::Channel&)>& wanted = {});

}  // namespace navint::tools
