#pragma once
// A small writer and reader of MCAP files (https://mcap.dev, format version 0): the records navint
// records and replays — Header, Schema, Channel, Message, DataEnd, Footer — unchunked, with no
// summary section (readers scan the data section; Foxglove and the @mcap/core reader open such
// files). No C++ MCAP library is packaged in Debian 12. The reader skips record kinds it does not
// use (as the format asks) and refuses a file that is not MCAP or is cut short, naming the offset.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace navint::mcap {

struct Schema {
    std::uint16_t id = 0;  // 1 and up; 0 means "no schema"
    std::string name;
    std::string encoding;  // e.g. "omgidl"
    std::string data;
};

struct Channel {
    std::uint16_t id = 0;
    std::uint16_t schema_id = 0;
    std::string topic;
    std::string message_encoding;  // e.g. "cdr"
    std::map<std::string, std::string> metadata;
};

struct Message {
    std::uint16_t channel_id = 0;
    std::uint32_t sequence = 0;
    std::uint64_t log_time_ns = 0;
    std::uint64_t publish_time_ns = 0;
    std::vector<std::uint8_t> data;
};

class Writer {
public:
    /// Creates (truncates) the file and writes the magic and the header; FileError when it cannot.
    Writer(const std::filesystem::path& path, const std::string& library = "navint");
    ~Writer();
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
    std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                              const std::map<std::string, std::string>& metadata = {});
    void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
               std::span<const std::uint8_t> data);
    /// Data end, footer and closing magic (also on destruction).
    void close();
    std::uint64_t messages() const { return messages_; }

private:
    void record(std::uint8_t opcode, const std::string& body);

    std::filesystem::path path_;
    std::ofstream out_;
    std::uint16_t next_schema_ = 1, next_channel_ = 0;
    std::map<std::uint16_t, std::uint32_t> sequence_;
    std::uint64_t messages_ = 0;
    bool closed_ = false;
};

struct Contents {
    std::string profile;
    std::string library;
    std::map<std::uint16_t, Schema> schemas;
    std::map<std::uint16_t, Channel> channels;
    std::vector<Message> messages;  // in file order
};

/// Reads a whole file (FileError naming the file, the byte offset and the problem).
Contents read(const std::filesystem::path& path);

}  // namespace navint::mcap
