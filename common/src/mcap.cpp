#include "navint/common/mcap.hpp"

#include "navint/common/error.hpp"

#include <cstring>
#include <iterator>

namespace navint::mcap {

namespace {

constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Op : std::uint8_t { header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05, data_end = 0x0F };

template <class T>
void put(std::string& b, T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i)
        b.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xFF));
}
void put_string(std::string& b, const std::string& s) {
    put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
    b += s;
}

/// Reads little-endian fields from one record's body, failing with the file offset.
class Cursor {
public:
    Cursor(const std::string& file, const std::uint8_t* data, std::size_t size, std::uint64_t offset)
        : file_(file), data_(data), size_(size), offset_(offset) {}
    template <class T>
    T get(const char* what) {
        need(sizeof(T), what);
        std::uint64_t v = 0;
        for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(data_[pos_ + i]) << (8 * i);
        pos_ += sizeof(T);
        return static_cast<T>(v);
    }
    std::string string(const char* what) {
        const auto n = get<std::uint32_t>(what);
        need(n, what);
        std::string s(reinterpret_cast<const char*>(data_ + pos_), n);
        pos_ += n;
        return s;
    }
    std::map<std::string, std::string> map(const char* what) {
        const auto bytes = get<std::uint32_t>(what);
        need(bytes, what);
        const std::size_t end = pos_ + bytes;
        std::map<std::string, std::string> m;
        while (pos_ < end) {
            std::string k = string(what);
            m[k] = string(what);
        }
        return m;
    }
    std::vector<std::uint8_t> rest() {
        std::vector<std::uint8_t> v(data_ + pos_, data_ + size_);
        pos_ = size_;
        return v;
    }

private:
    void need(std::size_t n, const char* what) const {
        if (pos_ + n > size_)
            throw FileError(file_, "byte " + std::to_string(offset_ + pos_),
                            std::string("record cut short in ") + what);
    }
    const std::string& file_;
    const std::uint8_t* data_;
    std::size_t size_;
    std::uint64_t offset_;
    std::size_t pos_ = 0;
};

}  // namespace

Writer::Writer(const std::filesystem::path& path, const std::string& library) : path_(path) {
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw FileError(path.string(), "", "cannot open for writing");
    out_.write(kMagic, sizeof kMagic);
    std::string b;
    put_string(b, "");  // profile: none (the schema and message encodings say what is inside)
    put_string(b, library);
    record(header, b);
}

Writer::~Writer() {
    try {
        close();
    } catch (...) {  // a destructor must not throw; close() explicitly to see errors
    }
}

void Writer::record(std::uint8_t opcode, const std::string& body) {
    std::string head;
    head.push_back(static_cast<char>(opcode));
    put<std::uint64_t>(head, body.size());
    out_.write(head.data(), static_cast<std::streamsize>(head.size()));
    out_.write(body.data(), static_cast<std::streamsize>(body.size()));
    if (!out_) throw FileError(path_.string(), "", "write failed (disk full?)");
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
    const std::uint16_t id = next_schema_++;
    std::string b;
    put<std::uint16_t>(b, id);
    put_string(b, name);
    put_string(b, encoding);
    put_string(b, data);
    record(schema, b);
    return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& encoding,
                                  const std::map<std::string, std::string>& metadata) {
    const std::uint16_t id = next_channel_++;
    std::string b;
    put<std::uint16_t>(b, id);
    put<std::uint16_t>(b, schema_id);
    put_string(b, topic);
    put_string(b, encoding);
    std::string m;
    for (const auto& [k, v] : metadata) {
        put_string(m, k);
        put_string(m, v);
    }
    put<std::uint32_t>(b, static_cast<std::uint32_t>(m.size()));
    b += m;
    record(channel, b);
    return id;
}

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                   std::span<const std::uint8_t> data) {
    std::string b;
    put<std::uint16_t>(b, channel_id);
    put<std::uint32_t>(b, sequence_[channel_id]++);
    put<std::uint64_t>(b, log_time_ns);
    put<std::uint64_t>(b, publish_time_ns);
    b.append(reinterpret_cast<const char*>(data.data()), data.size());
    record(message, b);
    ++messages_;
}

void Writer::close() {
    if (closed_) return;
    closed_ = true;
    std::string end;
    put<std::uint32_t>(end, 0);  // data section CRC: not computed
    record(data_end, end);
    std::string f;
    put<std::uint64_t>(f, 0);  // no summary section
    put<std::uint64_t>(f, 0);
    put<std::uint32_t>(f, 0);
    record(footer, f);
    out_.write(kMagic, sizeof kMagic);
    out_.close();
    if (!out_) throw FileError(path_.string(), "", "could not finish the file");
}

Contents read(const std::filesystem::path& path) {
    const std::string file = path.string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(file, "", "cannot open file");
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.size() < 2 * sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
        throw FileError(file, "byte 0", "not an MCAP file (no MCAP magic)");
    Contents c;
    std::size_t pos = sizeof kMagic;
    bool ended = false;
    while (!ended) {
        if (pos + 9 > bytes.size()) throw FileError(file, "byte " + std::to_string(pos), "file cut short (no footer)");
        const std::uint8_t op = bytes[pos];
        std::uint64_t length = 0;
        for (int i = 0; i < 8; ++i)
            length |= static_cast<std::uint64_t>(bytes[pos + 1 + static_cast<std::size_t>(i)]) << (8 * i);
        const std::size_t body = pos + 9;
        if (length > bytes.size() - body)
            throw FileError(file, "byte " + std::to_string(pos),
                            "record of " + std::to_string(length) + " bytes runs past the end");
        Cursor r(file, bytes.data() + body, static_cast<std::size_t>(length), body);
        switch (op) {
            case header:
                c.profile = r.string("header");
                c.library = r.string("header");
                break;
            case schema: {
                Schema s;
                s.id = r.get<std::uint16_t>("schema");
                s.name = r.string("schema");
                s.encoding = r.string("schema");
                s.data = r.string("schema");
                c.schemas[s.id] = std::move(s);
                break;
            }
            case channel: {
                Channel ch;
                ch.id = r.get<std::uint16_t>("channel");
                ch.schema_id = r.get<std::uint16_t>("channel");
                ch.topic = r.string("channel");
                ch.message_encoding = r.string("channel");
                ch.metadata = r.map("channel");
                if (ch.schema_id != 0 && !c.schemas.count(ch.schema_id))
                    throw FileError(file, "byte " + std::to_string(pos),
                                    "channel " + std::to_string(ch.id) + " names schema " +
                                        std::to_string(ch.schema_id) + ", which comes nowhere before it");
                c.channels[ch.id] = std::move(ch);
                break;
            }
            case message: {
                Message m;
                m.channel_id = r.get<std::uint16_t>("message");
                m.sequence = r.get<std::uint32_t>("message");
                m.log_time_ns = r.get<std::uint64_t>("message");
                m.publish_time_ns = r.get<std::uint64_t>("message");
                m.data = r.rest();
                if (!c.channels.count(m.channel_id))
                    throw FileError(
                        file, "byte " + std::to_string(pos),
                        "message on channel " + std::to_string(m.channel_id) + ", which comes nowhere before it");
                c.messages.push_back(std::move(m));
                break;
            }
            case footer:
                ended = true;
                break;
            default:
                break;  // data end, and record kinds this reader does not use
        }
        pos = body + static_cast<std::size_t>(length);
    }
    if (pos + sizeof kMagic > bytes.size() || std::memcmp(bytes.data() + pos, kMagic, sizeof kMagic) != 0)
        throw FileError(file, "byte " + std::to_string(pos), "no closing MCAP magic after the footer");
    return c;
}

}  // namespace navint::mcap
