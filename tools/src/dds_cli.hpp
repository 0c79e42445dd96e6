#pragma once
// What the DDS tools (spy, record, replay, view) share: the options that say where to connect, topic
// wildcards, and how a recording names each channel's DDS type and orders its messages.

#include "navint/common/mcap.hpp"
#include "navint/dds/participant.hpp"

#include <CLI/CLI.hpp>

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
