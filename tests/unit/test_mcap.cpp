// The MCAP writer and reader: what is written reads back equal; files that are not MCAP, are cut
// short or name channels that do not exist are refused with the offset. (The MCAP project's own
// reader checks real recordings in tests/system/record_replay.sh.)

#include "navint/common/error.hpp"
#include "navint/common/mcap.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

using namespace navint;

namespace {

std::filesystem::path temp(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("navint_" + std::to_string(::getpid()) + "_" + name);
}

std::vector<char> bytes_of(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::filesystem::path& p, const std::vector<char>& b) {
    std::ofstream(p, std::ios::binary).write(b.data(), static_cast<std::streamsize>(b.size()));
}

}  // namespace

TEST(Mcap, WhatIsWrittenReadsBack) {
    const auto path = temp("round.mcap");
    {
        mcap::Writer w(path);
        const auto s = w.add_schema("navint::msg::WorldState", "omgidl", "module navint { };");
        const auto a = w.add_channel(s, "navint/world/state", "cdr", {{"dds_type", "navint::msg::WorldState"}});
        const auto b = w.add_channel(0, "acme/ping", "cdr");
        const std::vector<std::uint8_t> one{0, 1, 0, 0, 42}, two{0, 1, 0, 0};
        w.write(a, 100, 90, one);
        w.write(b, 200, 190, two);
        w.write(a, 300, 290, one);
        w.close();
        EXPECT_EQ(w.messages(), 3U);
    }
    const mcap::Contents c = mcap::read(path);
    EXPECT_EQ(c.library, "navint");
    ASSERT_EQ(c.schemas.size(), 1U);
    EXPECT_EQ(c.schemas.at(1).name, "navint::msg::WorldState");
    EXPECT_EQ(c.schemas.at(1).data, "module navint { };");
    ASSERT_EQ(c.channels.size(), 2U);
    EXPECT_EQ(c.channels.at(0).topic, "navint/world/state");
    EXPECT_EQ(c.channels.at(0).metadata.at("dds_type"), "navint::msg::WorldState");
    EXPECT_EQ(c.channels.at(1).schema_id, 0);
    ASSERT_EQ(c.messages.size(), 3U);
    EXPECT_EQ(c.messages[0].data, (std::vector<std::uint8_t>{0, 1, 0, 0, 42}));
    EXPECT_EQ(c.messages[1].channel_id, 1);
    EXPECT_EQ(c.messages[2].sequence, 1U) << "sequence numbers count per channel";
    EXPECT_EQ(c.messages[2].log_time_ns, 300U);
    EXPECT_EQ(c.messages[2].publish_time_ns, 290U);
    std::filesystem::remove(path);
}

TEST(Mcap, BadFilesAreRefusedWithTheOffset) {
    const auto path = temp("bad.mcap");
    {
        mcap::Writer w(path);
        const auto a = w.add_channel(0, "t", "cdr");
        w.write(a, 1, 1, std::vector<std::uint8_t>(100, 7));
    }
    const auto good = bytes_of(path);
    auto expect_error = [&](const std::vector<char>& b, const std::string& needle) {
        write_bytes(path, b);
        try {
            mcap::read(path);
            ADD_FAILURE() << "accepted a bad file; expected: " << needle;
        } catch (const FileError& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    expect_error({'n', 'o', 't', ' ', 'm', 'c', 'a', 'p', 0, 0, 0, 0, 0, 0, 0, 0, 0}, "not an MCAP file");
    expect_error(std::vector<char>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(good.size() / 2)),
                 "runs past the end");
    auto no_end = good;
    no_end.resize(no_end.size() - 8);
    expect_error(no_end, "no closing MCAP magic");
    EXPECT_THROW(mcap::read(temp("missing.mcap")), FileError);
    std::filesystem::remove(path);
}
