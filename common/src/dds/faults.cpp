#include "navint/dds/faults.hpp"

#include "navint/common/error.hpp"

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <random>

namespace navint::dds {

Faults parse_faults(std::string_view text) {
    Faults faults;
    auto bad = [&](std::string_view entry, const std::string& why) {
        return ConfigError("NAVINT_FAULTS='" + std::string(text) + "': '" + std::string(entry) + "': " + why);
    };
    const std::string_view all = text;
    for (std::size_t begin = 0; begin <= all.size();) {
        const auto comma = std::min(all.find(',', begin), all.size());
        const std::string_view entry = all.substr(begin, comma - begin);
        begin = comma + 1;
        const auto equals = entry.find('=');
        if (equals == std::string_view::npos) throw bad(entry, "expected loss=PERCENT or partition=FILE");
        const std::string_view key = entry.substr(0, equals);
        const std::string_view value = entry.substr(equals + 1);
        if (key == "loss") {
            int percent = -1;
            const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), percent);
            if (error != std::errc() || end != value.data() + value.size() || percent < 0 || percent > 100)
                throw bad(entry, "the loss is a whole percentage, 0..100");
            faults.loss_percent = percent;
        } else if (key == "partition") {
            if (value.empty()) throw bad(entry, "the partition needs a file name");
            faults.partition_file = std::string(value);
        } else {
            throw bad(entry, "unknown fault (known: loss, partition)");
        }
    }
    return faults;
}

std::optional<Faults> faults_from_env() {
    const char* env = std::getenv("NAVINT_FAULTS");
    if (env == nullptr || *env == '\0') return std::nullopt;
    return parse_faults(env);
}

std::string describe(const Faults& faults) {
    std::string text = "fault injection (NAVINT_FAULTS): UDP only, " + std::to_string(faults.loss_percent) +
                       "% of the datagrams sent dropped at random";
    if (!faults.partition_file.empty()) text += ", all of them while " + faults.partition_file + " exists";
    return text;
}

void inject(const Faults& faults, eprosima::fastdds::dds::DomainParticipantQos& qos, bool loopback_only) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    if (loopback_only) udp->interfaceWhiteList.emplace_back("127.0.0.1");
    const int percent = faults.loss_percent;
    const std::string file = faults.partition_file;
    // true: drop. Called on Fast DDS's sending threads; each has its own generator.
    udp->messages_filter_ = [percent, file](eprosima::fastrtps::rtps::CDRMessage_t& /*message*/) {
        if (!file.empty()) {
            std::error_code ec;
            if (std::filesystem::exists(file, ec)) return true;
        }
        if (percent <= 0) return false;
        thread_local std::minstd_rand random(std::random_device{}());
        return std::uniform_int_distribution<int>(0, 99)(random) < percent;
    };
    qos.transport().user_transports.clear();
    qos.transport().user_transports.push_back(udp);
    qos.transport().use_builtin_transports = false;
}

}  // namespace navint::dds
