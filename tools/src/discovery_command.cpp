// `navint discovery`: a Fast DDS discovery server for navint's hosts, as `fastdds discovery` runs one
// (same wire protocol and server GUID prefixes), in navint's own binary so a host or container that
// has navint needs nothing else.

#include "commands.hpp"

#include "navint/common/app.hpp"
#include "navint/common/logging.hpp"
#include "navint/dds/participant.hpp"

#include <spdlog/spdlog.h>

namespace navint::tools {

namespace {

struct DiscoveryCli {
    int id = 0;
    std::string listen = "0.0.0.0:11811";
    std::string log_level;
};

int run_discovery(const DiscoveryCli& c) {
    logging::setup(c.log_level);
    app::install_signal_handlers();
    dds::ParticipantOptions o;
    o.name = "navint-discovery";
    o.serve_discovery = std::pair(c.id, c.listen);
    o.security_dir = "";  // see ParticipantOptions::serve_discovery
    dds::Participant server(o);
    spdlog::info(
        "navint discovery: server {} listening on UDPv4 {} (clients: NAVINT_DISCOVERY_SERVER={}{}); Ctrl-C stops", c.id,
        c.listen, std::string(static_cast<std::size_t>(c.id), ';'), c.listen);
    while (!app::wait_for_shutdown(std::chrono::seconds(1))) {
    }
    return 0;
}

}  // namespace

void add_discovery_command(CLI::App& app) {
    auto c = std::make_shared<DiscoveryCli>();
    auto* cmd = app.add_subcommand("discovery", "a discovery server for navint's hosts");
    cmd->add_option("--id", c->id, "server id: its position in the clients' server list")
        ->check(CLI::Range(0, 255))
        ->capture_default_str();
    cmd->add_option("--listen", c->listen, "UDPv4 address and port to listen on (the clients name this address)")
        ->capture_default_str();
    navint::cli::add_log_level_option(*cmd, c->log_level);
    cmd->callback([c] { command_result() = app::guarded_main("navint discovery", [&] { return run_discovery(*c); }); });
}

}  // namespace navint::tools
