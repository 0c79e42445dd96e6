#pragma once
// Recorded AIS traffic as navint's world (issue 11): decoded CSV (columns found by their header
// names) and raw NMEA !AIVDM/!AIVDO sentences (position reports of types 1, 2, 3 and 18, static
// data of types 5 and 24 for the vessel class and name; multi-sentence messages; checksums
// verified), projected to local metres around an origin, cleaned of outliers and interpolated per
// vessel to any time. Bad rows and sentences are counted and skipped, with the first few named.

#include "navint/common/geometry.hpp"
#include "navint/common/scenario.hpp"

#include <cstdint>
#include <filesystem>
#include <istream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace navint::ais {

/// One position report.
struct Report {
    double time_s = 0.0;  // seconds since 1970-01-01 UTC
    std::uint32_t mmsi = 0;
    double lat_deg = 0.0;
    double lon_deg = 0.0;
    std::optional<double> cog_deg;      // course over ground, nautical
    std::optional<double> sog_kn;       // speed over ground
    std::optional<double> heading_deg;  // true heading, nautical
};

/// What static data says about a vessel (NMEA types 5 and 24, or a CSV's type column).
struct Vessel {
    std::string name;
    std::optional<int> ship_type;  // the ITU-R M.1371 type code, 0–99
};

/// A ship-type code as navint's class: 35 military → navy, 30 fishing, 31/32/52 tug, 36/37
/// pleasure, 60–69 passenger, 70–79 merchant, 80–89 tanker; anything else unknown.
AgentClass class_of_ship_type(int ship_type);

/// What reading a file found.
struct ReadStats {
    std::uint64_t lines = 0;
    std::uint64_t reports = 0;
    std::uint64_t bad = 0;                     // rows or sentences skipped (see `first_errors`)
    std::map<std::string, std::uint64_t> why;  // reason → count
    std::vector<std::string> first_errors;     // "FILE:LINE: problem", the first 10
    void skip(const std::string& where, const std::string& reason, const std::string& detail);
};

struct Recording {
    std::vector<Report> reports;              // in file order
    std::map<std::uint32_t, Vessel> vessels;  // static data, where any came
    ReadStats stats;
};

/// Seconds since the epoch of "2016-01-12 13:02:11.218", "2016-01-12T13:02:11Z" or a plain number
/// of seconds; nullopt otherwise.
std::optional<double> parse_time(std::string_view text);

/// Decoded CSV with a header naming at least a time, the MMSI, latitude and longitude (matched by
/// name, case-insensitive: Time|Timestamp|BaseDateTime, MMSI, Lat…, Lon…; optional COG…, SOG…,
/// Heading…, and a ship type column VesselType|ShipType). Throws FileError when the file cannot be
/// read or the header lacks a required column.
Recording read_csv(const std::filesystem::path& path);
/// The same from a stream; `name` is the file in messages.
Recording read_csv(std::istream& in, const std::string& name);

/// Raw NMEA VDM/VDO sentences of any talker, one per line, each with its time: a tag block (\c:EPOCH*hh\!AIVDM…) or a
/// leading time (epoch seconds, or a date as parse_time takes) before the '!'.
class NmeaDecoder {
public:
    /// Decodes one line; a completed position report is appended to `out.reports`, static data to
    /// `out.vessels`; problems are counted in `out.stats` under `where`.
    void feed(std::string_view line, const std::string& where, Recording& out);

private:
    struct Partial {
        int count = 0;
        int next = 1;
        std::string payload;
        int fill = 0;
    };
    std::map<std::string, Partial> partial_;  // by sequence id and channel
};

/// Throws FileError when the file cannot be read.
Recording read_nmea(const std::filesystem::path& path);
Recording read_nmea(std::istream& in, const std::string& name);
/// By content: NMEA where any of the first 100 lines holds a VDM/VDO sentence of any talker
/// (!AIVDM, !BSVDM, !ABVDM…), otherwise CSV.
Recording read_file(const std::filesystem::path& path);

/// Degrees to local metres and back around an origin: y along the meridian (the WGS84 meridian
/// arc from the origin's latitude), x along the parallel (exact at every latitude); nautical
/// headings keep their meaning. Within a few tens of km distances are right to 0.1%.
class Projection {
public:
    Projection(double origin_lat_deg, double origin_lon_deg);
    Vec2 to_local(double lat_deg, double lon_deg) const;
    /// {lat, lon} in degrees.
    std::pair<double, double> to_geo(Vec2 p) const;
    double origin_lat_deg() const { return lat0_deg_; }
    double origin_lon_deg() const { return lon0_deg_; }

private:
    double lat0_deg_, lon0_deg_, m0_;
};

/// A vessel's state at one moment.
struct Sample {
    std::uint32_t mmsi = 0;
    Vec2 position;
    double heading_rad = 0.0;  // nautical: course over ground under way (≥ 0.5 kn), else the true heading if reported
    double speed_mps = 0.0;
};

struct TrackOptions {
    double max_speed_mps = 30.0;  // a report implying more than this from the vessel's last is an outlier
    double max_gap_s = 360.0;     // a vessel silent longer disappears until it reports again
    double linger_s = 30.0;       // after its last report a vessel stays this long, dead-reckoned
};

/// One accepted report of a vessel, in local metres.
struct TrackPoint {
    double t = 0.0;
    Vec2 p;
    double heading_rad = 0.0;  // the course over ground under way, else the true heading (Sample's)
    double speed_mps = 0.0;
    std::optional<double> sog_mps;  // as reported (none: not available)
    std::optional<double> cog_rad;  // as reported (none: not available)
};

/// Every vessel's reports in local metres, outliers removed, ready to sample at any time.
class Tracks {
public:
    Tracks(const Recording& recording, const Projection& projection, TrackOptions options = {});

    double start_s() const { return start_s_; }
    double end_s() const { return end_s_; }
    std::uint64_t outliers() const { return outliers_; }
    std::uint64_t duplicates() const { return duplicates_; }  // reports of a vessel at a time it already had
    std::vector<std::uint32_t> vessels() const;
    /// The vessels present at `time_s` (between two reports no further apart than max_gap_s, or
    /// within linger_s of the last one), interpolated linearly (position, speed; heading along
    /// the shorter turn), sorted by MMSI.
    void sample(double time_s, std::vector<Sample>& out) const;
    /// Every vessel's accepted reports in time order, by MMSI (what a tracker takes in).
    const std::map<std::uint32_t, std::vector<TrackPoint>>& points() const { return tracks_; }

private:
    using Point = TrackPoint;
    std::map<std::uint32_t, std::vector<Point>> tracks_;
    TrackOptions options_;
    double start_s_ = 0.0, end_s_ = 0.0;
    std::uint64_t outliers_ = 0;
    std::uint64_t duplicates_ = 0;
};

/// The centre of a recording's positions (the median latitude and longitude: one wild report does
/// not move it), for a projection's origin.
std::pair<double, double> centre_of(const Recording& recording);

}  // namespace navint::ais
