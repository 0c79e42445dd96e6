#include "navint/common/ais.hpp"

#include "navint/common/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

namespace navint::ais {

namespace {

constexpr double kKnot = 1852.0 / 3600.0;

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '"')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '"'))
        s.remove_suffix(1);
    return s;
}

std::optional<double> number(std::string_view s) {
    s = trim(s);
    if (s.empty()) return std::nullopt;
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::vector<std::string_view> split(std::string_view line, char sep) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (true) {
        const auto at = line.find(sep, start);
        out.push_back(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
        if (at == std::string_view::npos) return out;
        start = at + 1;
    }
}

/// Days since 1970-01-01 of a civil date (H. Hinnant's algorithm).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
    y -= m <= 2;
    const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
    const auto yoe = static_cast<unsigned>(y - era * 400);
    const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
    const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

bool position_valid(double lat, double lon) { return std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0; }

std::uint8_t nmea_checksum(std::string_view body) {
    std::uint8_t sum = 0;
    for (char c : body) sum ^= static_cast<std::uint8_t>(c);
    return sum;
}

/// The bits of an armored AIS payload.
class Bits {
public:
    Bits(std::string_view payload, int fill) {
        for (char c : payload) {
            int v = static_cast<unsigned char>(c) - 48;
            if (v > 40) v -= 8;
            for (int b = 5; b >= 0; --b) bits_.push_back(((v >> b) & 1) != 0);
        }
        bits_.resize(bits_.size() - std::min(bits_.size(), static_cast<std::size_t>(std::clamp(fill, 0, 5))));
    }
    static bool valid_char(char c) { return (c >= '0' && c <= 'W') || (c >= '`' && c <= 'w'); }
    std::size_t size() const { return bits_.size(); }
    std::uint32_t u(std::size_t start, std::size_t len) const {
        std::uint32_t v = 0;
        for (std::size_t i = 0; i < len; ++i) v = (v << 1) | (start + i < bits_.size() && bits_[start + i] ? 1U : 0U);
        return v;
    }
    std::int32_t s(std::size_t start, std::size_t len) const {
        const std::uint32_t v = u(start, len);
        const std::uint32_t sign = 1U << (len - 1);
        return static_cast<std::int32_t>((v ^ sign)) - static_cast<std::int32_t>(sign);
    }
    std::string text(std::size_t start, std::size_t chars) const {
        std::string out;
        for (std::size_t i = 0; i < chars; ++i) {
            const std::uint32_t c = u(start + 6 * i, 6);
            out.push_back(static_cast<char>(c < 32 ? c + 64 : c));
        }
        while (!out.empty() && (out.back() == '@' || out.back() == ' ')) out.pop_back();
        return out;
    }

private:
    std::vector<bool> bits_;
};

}  // namespace

AgentClass class_of_ship_type(int t) {
    if (t == 35) return AgentClass::navy;
    if (t == 30) return AgentClass::fishing;
    if (t == 31 || t == 32 || t == 52) return AgentClass::tug;
    if (t == 36 || t == 37) return AgentClass::pleasure;
    if (t >= 60 && t <= 69) return AgentClass::passenger;
    if (t >= 70 && t <= 79) return AgentClass::merchant;
    if (t >= 80 && t <= 89) return AgentClass::tanker;
    return AgentClass::unknown;
}

void ReadStats::skip(const std::string& where, const std::string& reason, const std::string& detail) {
    ++bad;
    ++why[reason];
    if (first_errors.size() < 10) first_errors.push_back(where + ": " + reason + (detail.empty() ? "" : ": " + detail));
}

std::optional<double> parse_time(std::string_view text) {
    text = trim(text);
    if (const auto n = number(text)) return n;
    // YYYY-MM-DD[ T]HH:MM:SS[.fff][Z]
    if (text.size() < 19 || text[4] != '-' || text[7] != '-' || (text[10] != ' ' && text[10] != 'T') ||
        text[13] != ':' || text[16] != ':')
        return std::nullopt;
    if (text.back() == 'Z') text.remove_suffix(1);
    // Digits only ("4e16" is a number of four characters, not a year), the seconds with a fraction.
    const auto digits = [](std::string_view f) {
        return !f.empty() && std::all_of(f.begin(), f.end(), [](char c) { return c >= '0' && c <= '9'; });
    };
    const std::string_view seconds = text.substr(17);
    const std::string_view whole_seconds = seconds.substr(0, seconds.find('.'));
    if (!digits(text.substr(0, 4)) || !digits(text.substr(5, 2)) || !digits(text.substr(8, 2)) ||
        !digits(text.substr(11, 2)) || !digits(text.substr(14, 2)) || !digits(whole_seconds) ||
        (whole_seconds.size() < seconds.size() && !digits(seconds.substr(whole_seconds.size() + 1))))
        return std::nullopt;
    const auto y = number(text.substr(0, 4)), mo = number(text.substr(5, 2)), d = number(text.substr(8, 2));
    const auto h = number(text.substr(11, 2)), mi = number(text.substr(14, 2)), s = number(seconds);
    if (!y || !mo || !d || !h || !mi || !s || *y < 1 || *mo < 1 || *mo > 12 || *d < 1 || *d > 31 || *h > 23 ||
        *mi > 59 || *s >= 61)
        return std::nullopt;
    const auto days =
        days_from_civil(static_cast<std::int64_t>(*y), static_cast<unsigned>(*mo), static_cast<unsigned>(*d));
    return static_cast<double>(days) * 86400.0 + *h * 3600.0 + *mi * 60.0 + *s;
}

namespace {
std::ifstream open(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) throw FileError(path.string(), "", "cannot open file");
    return in;
}
}  // namespace

Recording read_csv(const std::filesystem::path& path) {
    std::ifstream in = open(path);
    return read_csv(in, path.string());
}

Recording read_csv(std::istream& in, const std::string& name) {
    Recording out;
    std::string line;
    if (!std::getline(in, line)) throw FileError(name, "header", "empty file");
    ++out.stats.lines;
    const auto header = split(line, ',');
    std::optional<std::size_t> time, mmsi, lat, lon, cog, sog, heading, type;
    for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string h = lower(trim(header[i]));
        auto take = [&](std::optional<std::size_t>& col, bool match) {
            if (match && !col) col = i;
        };
        take(time, h == "time" || h == "timestamp" || h == "basedatetime" || h == "datetime" || h.starts_with("time"));
        take(mmsi, h == "mmsi");
        take(lat, h.starts_with("lat"));
        take(lon, h.starts_with("lon"));
        take(cog, h.starts_with("cog") || h.starts_with("course"));
        take(sog, h.starts_with("sog") || h.starts_with("speed"));
        take(heading, h.starts_with("heading") || h.starts_with("true_heading") || h.starts_with("hdg"));
        take(type, h == "vesseltype" || h == "shiptype" || h == "ship_type" || h == "vessel_type");
    }
    for (const auto& [col, what] :
         {std::pair{time, "a time (Time, Timestamp or BaseDateTime)"}, std::pair{mmsi, "MMSI"},
          std::pair{lat, "latitude (Lat…)"}, std::pair{lon, "longitude (Lon…)"}}) {
        if (!col) throw FileError(name, "header", std::string("no column for ") + what + " in '" + line + "'");
    }
    while (std::getline(in, line)) {
        ++out.stats.lines;
        if (trim(line).empty()) continue;
        const std::string where = fmt::format("{}:{}", name, out.stats.lines);
        const auto f = split(line, ',');
        if (f.size() != header.size()) {
            out.stats.skip(where, "wrong number of fields", fmt::format("{} (header: {})", f.size(), header.size()));
            continue;
        }
        Report r;
        const auto t = parse_time(f[*time]);
        if (!t) {
            out.stats.skip(where, "bad time", std::string(trim(f[*time])));
            continue;
        }
        r.time_s = *t;
        const auto id = number(f[*mmsi]);
        if (!id || *id < 1 || *id > 999999999 || *id != std::floor(*id)) {
            out.stats.skip(where, "bad MMSI", std::string(trim(f[*mmsi])));
            continue;
        }
        r.mmsi = static_cast<std::uint32_t>(*id);
        const auto la = number(f[*lat]), lo = number(f[*lon]);
        if (!la || !lo || !position_valid(*la, *lo)) {
            out.stats.skip(where, "bad position", fmt::format("'{}', '{}'", trim(f[*lat]), trim(f[*lon])));
            continue;
        }
        r.lat_deg = *la;
        r.lon_deg = *lo;
        auto optional_field = [&](const std::optional<std::size_t>& col, double max) -> std::optional<double> {
            if (!col) return std::nullopt;
            const auto v = number(f[*col]);
            return v && *v >= 0.0 && *v < max ? v : std::nullopt;  // "not available" codes (360, 511, 102.3) fall out
        };
        r.cog_deg = optional_field(cog, 360.0);
        r.sog_kn = optional_field(sog, 102.3);
        r.heading_deg = optional_field(heading, 360.0);
        if (type) {
            if (const auto v = number(f[*type]); v && *v >= 0 && *v <= 99)
                out.vessels[r.mmsi].ship_type = static_cast<int>(*v);
        }
        out.reports.push_back(r);
        ++out.stats.reports;
    }
    return out;
}

namespace {

/// A VDM or VDO sentence of any talker: AIVDM from a ship's transponder, BSVDM relayed by a base
/// station, ABVDM, ANVDM and the others that receivers and aggregators send.
bool is_vdm_or_vdo(std::string_view tag) {
    return tag.size() == 5 && std::isupper(static_cast<unsigned char>(tag[0])) != 0 &&
           std::isupper(static_cast<unsigned char>(tag[1])) != 0 && (tag.substr(2) == "VDM" || tag.substr(2) == "VDO");
}

/// Whether a line holds a VDM/VDO sentence anywhere ('!', a talker, VDM or VDO, a comma).
bool holds_nmea(std::string_view line) {
    for (auto bang = line.find('!'); bang != std::string_view::npos; bang = line.find('!', bang + 1)) {
        if (bang + 6 < line.size() && line[bang + 6] == ',' && is_vdm_or_vdo(line.substr(bang + 1, 5))) return true;
    }
    return false;
}

}  // namespace

void NmeaDecoder::feed(std::string_view line, const std::string& where, Recording& out) {
    line = trim(line);
    if (line.empty()) return;
    std::optional<double> time;
    if (line.front() == '\\') {  // tag block: \c:1452603731*hh\ (c: seconds, or milliseconds when large)
        const auto end = line.find('\\', 1);
        if (end == std::string_view::npos) {
            out.stats.skip(where, "unterminated tag block", "");
            return;
        }
        const std::string_view block = line.substr(1, end - 1);
        for (std::string_view field : split(block.substr(0, block.find('*')), ',')) {
            if (field.starts_with("c:")) {
                if (auto v = number(field.substr(2))) time = *v > 1e11 ? *v / 1000.0 : *v;
            }
        }
        line.remove_prefix(end + 1);
    } else if (line.front() != '!') {
        const auto bang = line.find('!');
        if (bang == std::string_view::npos) {
            out.stats.skip(where, "not an NMEA sentence", std::string(line.substr(0, 40)));
            return;
        }
        std::string_view prefix = trim(line.substr(0, bang));
        while (!prefix.empty() && (prefix.back() == ',' || prefix.back() == ';')) prefix.remove_suffix(1);
        time = parse_time(prefix);
        line.remove_prefix(bang);
    }
    const auto star = line.rfind('*');
    if (star == std::string_view::npos || star + 3 > line.size()) {
        out.stats.skip(where, "no checksum", "");
        return;
    }
    const std::string_view body = line.substr(1, star - 1);
    unsigned want = 0;
    const auto hex = line.substr(star + 1, 2);
    if (std::from_chars(hex.data(), hex.data() + 2, want, 16).ec != std::errc() || want != nmea_checksum(body)) {
        out.stats.skip(where, "bad checksum",
                       fmt::format("*{} where the sentence sums to {:02X}", hex, nmea_checksum(body)));
        return;
    }
    const auto f = split(body, ',');
    if (f.size() != 7 || !is_vdm_or_vdo(f[0])) {
        out.stats.skip(where, "not a VDM/VDO sentence", std::string(body.substr(0, 12)));
        return;
    }
    const auto count = number(f[1]), num = number(f[2]), fill = number(f[6]);
    if (!count || !num || !fill || *count < 1 || *count > 9 || *num < 1 || *num > *count || *fill < 0 || *fill > 5 ||
        !std::all_of(f[5].begin(), f[5].end(), Bits::valid_char)) {
        out.stats.skip(where, "bad fields", std::string(body));
        return;
    }
    std::string payload;
    int payload_fill = static_cast<int>(*fill);
    if (*count > 1) {
        const std::string key = std::string(f[3]) + "/" + std::string(f[4]);
        if (*num == 1) {
            if (partial_.contains(key)) out.stats.skip(where, "multi-sentence message never completed", key);
            partial_[key] = {static_cast<int>(*count), 2, std::string(f[5]), 0};
            return;
        }
        const auto it = partial_.find(key);
        if (it == partial_.end() || it->second.next != static_cast<int>(*num) ||
            it->second.count != static_cast<int>(*count)) {
            out.stats.skip(where, "sentence out of sequence", fmt::format("part {} of {}", *num, *count));
            if (it != partial_.end()) partial_.erase(it);
            return;
        }
        it->second.payload += f[5];
        if (++it->second.next <= it->second.count) return;
        payload = std::move(it->second.payload);
        partial_.erase(it);
    } else {
        payload = std::string(f[5]);
    }
    const Bits bits(payload, payload_fill);
    const std::uint32_t type = bits.u(0, 6);
    const std::uint32_t mmsi = bits.u(8, 30);
    const auto position = [&](std::size_t sog_at, std::size_t lon_at, std::size_t lat_at, std::size_t cog_at,
                              std::size_t heading_at) {
        if (!time) {
            out.stats.skip(where, "no time", "a tag block \\c:EPOCH\\ or a leading time is needed");
            return;
        }
        Report r;
        r.time_s = *time;
        r.mmsi = mmsi;
        r.lon_deg = bits.s(lon_at, 28) / 600000.0;
        r.lat_deg = bits.s(lat_at, 27) / 600000.0;
        if (!position_valid(r.lat_deg, r.lon_deg)) {
            out.stats.skip(where, "position not available", fmt::format("MMSI {}", mmsi));
            return;
        }
        if (const auto sog = bits.u(sog_at, 10); sog < 1023) r.sog_kn = sog / 10.0;
        if (const auto cog = bits.u(cog_at, 12); cog < 3600) r.cog_deg = cog / 10.0;
        if (const auto hdg = bits.u(heading_at, 9); hdg < 360) r.heading_deg = hdg;
        out.reports.push_back(r);
        ++out.stats.reports;
    };
    switch (type) {
        case 1:
        case 2:
        case 3:
            if (bits.size() < 168) break;
            position(50, 61, 89, 116, 128);
            return;
        case 18:
            if (bits.size() < 168) break;
            position(46, 57, 85, 112, 124);
            return;
        case 5:
            if (bits.size() < 424) break;
            out.vessels[mmsi].name = bits.text(112, 20);
            out.vessels[mmsi].ship_type = static_cast<int>(bits.u(232, 8));
            return;
        case 24:
            if (bits.size() < 160) break;
            if (bits.u(38, 2) == 0) {
                out.vessels[mmsi].name = bits.text(40, 20);
            } else {
                out.vessels[mmsi].ship_type = static_cast<int>(bits.u(40, 8));
            }
            return;
        default:
            ++out.stats.why["other message types (ignored)"];
            return;
    }
    out.stats.skip(where, "message too short", fmt::format("type {}, {} bits", type, bits.size()));
}

Recording read_nmea(const std::filesystem::path& path) {
    std::ifstream in = open(path);
    return read_nmea(in, path.string());
}

Recording read_nmea(std::istream& in, const std::string& name) {
    Recording out;
    NmeaDecoder decoder;
    std::string line;
    while (std::getline(in, line)) {
        ++out.stats.lines;
        decoder.feed(line, fmt::format("{}:{}", name, out.stats.lines), out);
    }
    return out;
}

Recording read_file(const std::filesystem::path& path) {
    std::ifstream in = open(path);
    // NMEA wherever a sentence is among the first lines (a recording may open with a time sentence,
    // a tag block on a line of its own or a comment), not only on the first.
    bool nmea = false;
    std::string line;
    for (int i = 0; i < 100 && !nmea && std::getline(in, line); ++i) nmea = holds_nmea(line);
    in.clear();
    in.seekg(0);
    return nmea ? read_nmea(in, path.string()) : read_csv(in, path.string());
}

namespace {
constexpr double kA = 6378137.0;          // WGS84
constexpr double kE2 = 6.69437999014e-3;  // first eccentricity squared
double meridian_arc(double phi) {         // metres from the equator
    const double e4 = kE2 * kE2, e6 = e4 * kE2;
    return kA * ((1 - kE2 / 4 - 3 * e4 / 64 - 5 * e6 / 256) * phi -
                 (3 * kE2 / 8 + 3 * e4 / 32 + 45 * e6 / 1024) * std::sin(2 * phi) +
                 (15 * e4 / 256 + 45 * e6 / 1024) * std::sin(4 * phi) - (35 * e6 / 3072) * std::sin(6 * phi));
}
double meridian_radius(double phi) {
    const double s = std::sin(phi);
    return kA * (1 - kE2) / std::pow(1 - kE2 * s * s, 1.5);
}
double parallel_radius(double phi) {  // N cos φ
    const double s = std::sin(phi);
    return kA / std::sqrt(1 - kE2 * s * s) * std::cos(phi);
}
}  // namespace

Projection::Projection(double origin_lat_deg, double origin_lon_deg)
    : lat0_deg_(origin_lat_deg), lon0_deg_(origin_lon_deg), m0_(meridian_arc(deg_to_rad(origin_lat_deg))) {}

Vec2 Projection::to_local(double lat_deg, double lon_deg) const {
    const double phi = deg_to_rad(lat_deg);
    return {parallel_radius(phi) * deg_to_rad(lon_deg - lon0_deg_), meridian_arc(phi) - m0_};
}

std::pair<double, double> Projection::to_geo(Vec2 p) const {
    double phi = deg_to_rad(lat0_deg_) + p.y_m / meridian_radius(deg_to_rad(lat0_deg_));
    for (int i = 0; i < 8; ++i) phi += (p.y_m - (meridian_arc(phi) - m0_)) / meridian_radius(phi);
    return {phi * 180.0 / std::numbers::pi, lon0_deg_ + p.x_m / parallel_radius(phi) * 180.0 / std::numbers::pi};
}

std::pair<double, double> centre_of(const Recording& recording) {
    std::vector<double> lat, lon;
    for (const Report& r : recording.reports) {
        lat.push_back(r.lat_deg);
        lon.push_back(r.lon_deg);
    }
    if (lat.empty()) return {0.0, 0.0};
    auto median = [](std::vector<double>& v) {
        std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    return {median(lat), median(lon)};
}

Tracks::Tracks(const Recording& recording, const Projection& projection, TrackOptions options) : options_(options) {
    std::map<std::uint32_t, std::vector<const Report*>> by_vessel;
    for (const Report& r : recording.reports) by_vessel[r.mmsi].push_back(&r);
    bool first = true;
    for (auto& entry : by_vessel) {  // no structured binding: a lambda below uses `reports`
        const std::uint32_t mmsi = entry.first;
        std::vector<const Report*>& reports = entry.second;
        std::stable_sort(reports.begin(), reports.end(),
                         [](const Report* a, const Report* b) { return a->time_s < b->time_s; });
        // Accept each report unless it implies an impossible speed from the last accepted one; a
        // vessel's first report must agree with its second (or be its only one).
        std::vector<Point> points;
        for (std::size_t i = 0; i < reports.size(); ++i) {
            const Report& r = *reports[i];
            Point p;
            p.t = r.time_s;
            p.p = projection.to_local(r.lat_deg, r.lon_deg);
            p.speed_mps = r.sog_kn.value_or(0.0) * kKnot;
            if (r.sog_kn) p.sog_mps = *r.sog_kn * kKnot;
            if (r.cog_deg) p.cog_rad = wrap_two_pi(deg_to_rad(*r.cog_deg));
            // Where it goes: the course over ground while under way (what the recognizer's
            // kinematics mean); the true heading at rest or where no course came.
            const bool under_way = r.sog_kn && *r.sog_kn >= 0.5;
            const auto course = r.cog_deg && (under_way || !r.heading_deg) ? r.cog_deg : r.heading_deg;
            p.heading_rad =
                course ? wrap_two_pi(deg_to_rad(*course)) : (points.empty() ? 0.0 : points.back().heading_rad);
            const auto plausible = [&](const Point& a, const Point& b) {
                const double dt = std::max(std::abs(b.t - a.t), 1.0);
                return distance(a.p, b.p) <= options_.max_speed_mps * dt + 50.0;  // 50 m of GPS noise
            };
            if (!points.empty() && points.back().t == p.t) {
                ++duplicates_;  // a second report at the same time (the same one, received twice): keep the first
                continue;
            }
            if (points.empty() && i + 1 < reports.size()) {
                // Check the first against the next report that is itself plausible with a later one.
                Point next;
                next.t = reports[i + 1]->time_s;
                next.p = projection.to_local(reports[i + 1]->lat_deg, reports[i + 1]->lon_deg);
                if (!plausible(p, next) && (i + 2 >= reports.size() || [&] {
                        Point after;
                        after.t = reports[i + 2]->time_s;
                        after.p = projection.to_local(reports[i + 2]->lat_deg, reports[i + 2]->lon_deg);
                        return plausible(next, after);
                    }())) {
                    ++outliers_;
                    continue;
                }
            } else if (!points.empty() && !plausible(points.back(), p)) {
                ++outliers_;
                continue;
            }
            points.push_back(p);
        }
        if (points.empty()) continue;
        start_s_ = first ? points.front().t : std::min(start_s_, points.front().t);
        end_s_ = first ? points.back().t : std::max(end_s_, points.back().t);
        first = false;
        tracks_[mmsi] = std::move(points);
    }
}

std::vector<std::uint32_t> Tracks::vessels() const {
    std::vector<std::uint32_t> out;
    for (const auto& [mmsi, points] : tracks_) out.push_back(mmsi);
    return out;
}

void Tracks::sample(double t, std::vector<Sample>& out) const {
    out.clear();
    for (const auto& [mmsi, points] : tracks_) {
        if (t < points.front().t) continue;
        const auto next =
            std::upper_bound(points.begin(), points.end(), t, [](double v, const Point& p) { return v < p.t; });
        const Point& a = *(next - 1);
        Sample s;
        s.mmsi = mmsi;
        if (next == points.end() || next->t - a.t > options_.max_gap_s) {
            // After the last report (or in a gap): dead-reckoned for a while, then gone.
            const double dt = t - a.t;
            if (dt > options_.linger_s) continue;
            s.position = a.p + heading_vector(a.heading_rad) * (a.speed_mps * dt);
            s.heading_rad = a.heading_rad;
            s.speed_mps = a.speed_mps;
        } else {
            const Point& b = *next;
            const double w = (t - a.t) / (b.t - a.t);
            s.position = a.p + (b.p - a.p) * w;
            s.speed_mps = a.speed_mps + (b.speed_mps - a.speed_mps) * w;
            s.heading_rad = wrap_two_pi(a.heading_rad + wrap_pi(b.heading_rad - a.heading_rad) * w);
        }
        out.push_back(s);
    }
}

}  // namespace navint::ais
