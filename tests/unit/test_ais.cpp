// AIS input (common/include/navint/common/ais.hpp): CSV by header names, NMEA sentences against
// published decodes (gpsd's test/sample.aivdm, checked there with the noaadata tools), checksums,
// multi-sentence messages, bad input counted; the projection's round trip; interpolation and
// outlier rejection; the Solent recording.

#include "ais_truth.hpp"
#include "navint/common/ais.hpp"
#include "navint/common/error.hpp"
#include "navint/simulator/ais_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace navint {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
    const auto path =
        std::filesystem::temp_directory_path() / ("navint_ais_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path) << text;
    return path;
}

TEST(Ais, TimesParseAsUtcSeconds) {
    EXPECT_DOUBLE_EQ(*ais::parse_time("1970-01-01 00:00:00"), 0.0);
    EXPECT_DOUBLE_EQ(*ais::parse_time("2016-01-12 13:02:11.218"), 1452603731.218);
    EXPECT_DOUBLE_EQ(*ais::parse_time("2016-01-12T13:02:11Z"), 1452603731.0);
    EXPECT_DOUBLE_EQ(*ais::parse_time("1452603731.5"), 1452603731.5);
    EXPECT_FALSE(ais::parse_time("2016-13-12 13:02:11"));
    EXPECT_FALSE(ais::parse_time("yesterday"));
    // Four characters that are a number but not a year (fuzz_ais: 4e16 overflowed the day count).
    EXPECT_FALSE(ais::parse_time("4e16-01-12 13:02:11.327"));
    EXPECT_FALSE(ais::parse_time("0000-01-12 13:02:11"));
    EXPECT_FALSE(ais::parse_time("2016-1.-12 13:02:11"));
    EXPECT_FALSE(ais::parse_time("2016-01-12 1e:02:11"));
}

TEST(Ais, CsvColumnsAreFoundByNameAndBadRowsAreCountedAndNamed) {
    const auto path = write_file("a.csv",
                                 "MMSI,BaseDateTime,LAT,LON,SOG,COG,Heading,VesselType\n"
                                 "235070762,2016-01-12T13:02:11,50.77,-1.09,5.9,157.8,511,70\n"
                                 "235070762,2016-01-12T13:02:21,50.7695,-1.0896,5.9,157.8,158,70\n"
                                 "235070762,2016-01-12T13:02:31,abc,-1.09,5.9,157.8,158,70\n"
                                 "235070762,2016-01-12T13:02:41,91,181,5.9,157.8,158,70\n"
                                 "12,2016-01-12T13:02:51\n"
                                 "x,2016-01-12T13:02:51,50.7,-1.0,1,1,1,1\n");
    const ais::Recording r = ais::read_csv(path);
    ASSERT_EQ(r.reports.size(), 2U);
    EXPECT_EQ(r.reports[0].mmsi, 235070762U);
    EXPECT_DOUBLE_EQ(r.reports[0].lat_deg, 50.77);
    EXPECT_DOUBLE_EQ(*r.reports[0].sog_kn, 5.9);
    EXPECT_FALSE(r.reports[0].heading_deg) << "511: not available";
    EXPECT_DOUBLE_EQ(*r.reports[1].heading_deg, 158.0);
    EXPECT_EQ(r.vessels.at(235070762U).ship_type, 70);
    EXPECT_EQ(ais::class_of_ship_type(70), AgentClass::merchant);
    EXPECT_EQ(r.stats.bad, 4U);
    EXPECT_EQ(r.stats.why.at("bad position"), 2U);
    EXPECT_EQ(r.stats.why.at("wrong number of fields"), 1U);
    EXPECT_EQ(r.stats.why.at("bad MMSI"), 1U);
    ASSERT_FALSE(r.stats.first_errors.empty());
    EXPECT_NE(r.stats.first_errors[0].find(path.string() + ":4: bad position: 'abc'"), std::string::npos)
        << r.stats.first_errors[0];
    std::filesystem::remove(path);
}

TEST(Ais, CsvWithoutAPositionColumnIsRefusedNamingIt) {
    const auto path = write_file("b.csv", "Time,MMSI,Latitude\n2016-01-12 13:02:11,1,50\n");
    try {
        ais::read_csv(path);
        FAIL() << "no longitude column";
    } catch (const FileError& e) {
        EXPECT_EQ(e.field(), "header");
        EXPECT_NE(e.problem().find("longitude"), std::string::npos) << e.problem();
    }
    std::filesystem::remove(path);
}

TEST(Ais, NmeaPositionReportsDecodeAsPublished) {
    ais::Recording r;
    ais::NmeaDecoder d;
    // gpsd test/sample.aivdm, type 1: MMSI 371798000, SOG 12.3, -123.395383333, 48.38163333333, COG 224, heading 215.
    d.feed("\\c:1452603731*00\\!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A", "t:1", r);
    // Type 1 with no heading (511): MMSI 440348000, SOG 0, -70.7582, 43.08015, COG 93.4.
    d.feed("1452603732.5 !AIVDM,1,1,,A,16SteH0P00Jt63hHaa6SagvJ087r,0*42", "t:2", r);
    ASSERT_EQ(r.reports.size(), 2U) << (r.stats.first_errors.empty() ? "" : r.stats.first_errors[0]);
    const ais::Report& a = r.reports[0];
    EXPECT_EQ(a.mmsi, 371798000U);
    EXPECT_DOUBLE_EQ(a.time_s, 1452603731.0);
    EXPECT_NEAR(a.lon_deg, -123.395383333, 1e-6);
    EXPECT_NEAR(a.lat_deg, 48.38163333333, 1e-6);
    EXPECT_NEAR(*a.sog_kn, 12.3, 1e-9);
    EXPECT_NEAR(*a.cog_deg, 224.0, 1e-9);
    EXPECT_DOUBLE_EQ(*a.heading_deg, 215.0);
    const ais::Report& b = r.reports[1];
    EXPECT_EQ(b.mmsi, 440348000U);
    EXPECT_DOUBLE_EQ(b.time_s, 1452603732.5);
    EXPECT_NEAR(b.lon_deg, -70.7582, 1e-6);
    EXPECT_NEAR(b.lat_deg, 43.08015, 1e-6);
    EXPECT_NEAR(*b.cog_deg, 93.4, 1e-9);
    EXPECT_FALSE(b.heading_deg);
    EXPECT_EQ(r.stats.bad, 0U);
}

/// A sentence with its checksum, for assembling multi-sentence messages in tests.
std::string sentence(const std::string& body) {
    unsigned sum = 0;
    for (char c : body) sum ^= static_cast<unsigned char>(c);
    char hex[3];
    std::snprintf(hex, sizeof hex, "%02X", sum);
    return "!" + body + "*" + hex;
}

TEST(Ais, NmeaBadChecksumsAndBrokenSequencesAreCounted) {
    ais::Recording r;
    ais::NmeaDecoder d;
    d.feed("1 !AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4B", "x:1", r);  // checksum off by one
    d.feed("1 !AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0", "x:2", r);     // none
    d.feed("!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A", "x:3", r);    // no time
    d.feed("hello", "x:4", r);
    d.feed("1 " + sentence("AIVDM,2,2,7,A,88888888880,2"), "x:5", r);  // part 2 of a message whose part 1 never came
    EXPECT_TRUE(r.reports.empty());
    EXPECT_EQ(r.stats.bad, 5U);
    EXPECT_EQ(r.stats.why.at("bad checksum"), 1U);
    EXPECT_EQ(r.stats.why.at("no checksum"), 1U);
    EXPECT_EQ(r.stats.why.at("no time"), 1U);
    EXPECT_EQ(r.stats.why.at("not an NMEA sentence"), 1U);
    EXPECT_EQ(r.stats.why.at("sentence out of sequence"), 1U);
    EXPECT_NE(r.stats.first_errors[0].find("x:1: bad checksum: *4B where the sentence sums to 4A"), std::string::npos)
        << r.stats.first_errors[0];
}

TEST(Ais, AnNmeaFileIsRecognizedByItsContentAndBadLinesAreNamed) {
    const auto path =
        write_file("c.nmea",
                   "\\c:1452603731*00\\!AIVDM,1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0*4A\n"
                   "2016-01-12 13:02:12 " +
                       sentence("AIVDM,2,1,3,B,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0") +
                       "\n"
                       "2016-01-12 13:02:12 " +
                       sentence("AIVDM,2,2,3,B,88888888880,2") +
                       "\n"
                       "1452603733 !AIVDM,1,1,,A,16SteH0P00Jt63hHaa6SagvJ087r,0*43\n");
    const ais::Recording r = ais::read_file(path);
    ASSERT_EQ(r.reports.size(), 1U);
    EXPECT_EQ(r.reports[0].mmsi, 371798000U);
    EXPECT_EQ(r.vessels.at(351759000U).name, "EVER DIADEM");
    EXPECT_EQ(r.stats.lines, 4U);
    ASSERT_EQ(r.stats.bad, 1U);
    EXPECT_NE(r.stats.first_errors[0].find(path.string() + ":4: bad checksum"), std::string::npos)
        << r.stats.first_errors[0];
    std::filesystem::remove(path);
}

TEST(Ais, EveryTalkerIsReadAndNmeaIsFoundBelowTheFirstLine) {
    // A base station's relay (!BSVDM) and an aggregator's (!ABVDM) of the same report; the file opens
    // with lines that are not sentences (a time sentence of another kind, a comment).
    const std::string body = "1,1,,A,15RTgt0PAso;90TKcjM8h6g208CQ,0";
    const auto path =
        write_file("talkers.nmea", "$PGHP,1,2016,1,12,13,2,11,0,,,,*00\n# relayed\n1452603731 " +
                                       sentence("BSVDM," + body) + "\n1452603732 " + sentence("ABVDM," + body) +
                                       "\n1452603733 " + sentence("GPGGA,1,2,3,4,5,6") + "\n");
    const ais::Recording r = ais::read_file(path);
    ASSERT_EQ(r.reports.size(), 2U) << (r.stats.first_errors.empty() ? "" : r.stats.first_errors[0]);
    EXPECT_EQ(r.reports[0].mmsi, 371798000U);
    EXPECT_DOUBLE_EQ(r.reports[1].time_s, 1452603732.0);
    EXPECT_EQ(r.stats.why.at("not a VDM/VDO sentence"), 1U);  // the GGA
    std::filesystem::remove(path);
}

TEST(Ais, MultiSentenceStaticDataGivesTheNameAndClass) {
    ais::Recording r;
    ais::NmeaDecoder d;
    // Type 5 in two sentences (gpsd's AIVDM documentation): MMSI 351759000, "EVER DIADEM", ship type 70.
    d.feed("5 " + sentence("AIVDM,2,1,3,B,55?MbV02;H;s<HtKR20EHE:0@T4@Dn2222222216L961O5Gf0NSQEp6ClRp8,0"), "m:1", r);
    d.feed("5 " + sentence("AIVDM,2,2,3,B,88888888880,2"), "m:2", r);
    ASSERT_EQ(r.stats.bad, 0U) << r.stats.first_errors[0];
    ASSERT_TRUE(r.vessels.contains(351759000U));
    EXPECT_EQ(r.vessels.at(351759000U).name, "EVER DIADEM");
    EXPECT_EQ(r.vessels.at(351759000U).ship_type, 70);
    EXPECT_TRUE(r.reports.empty());
}

TEST(Ais, ClassBPositionReportsDecode) {
    ais::Recording r;
    ais::NmeaDecoder d;
    // Type 18 (gpsd's AIVDM documentation): MMSI 338087471, SOG 0.1, -74.072133, 40.68454, COG 79.6, no heading.
    d.feed("7 !AIVDM,1,1,,A,B52K>;h00Fc>jpUlNV@ikwpUoP06,0*4C", "b:1", r);
    ASSERT_EQ(r.reports.size(), 1U) << (r.stats.first_errors.empty() ? "" : r.stats.first_errors[0]);
    EXPECT_EQ(r.reports[0].mmsi, 338087471U);
    EXPECT_NEAR(r.reports[0].lon_deg, -74.072133, 1e-5);  // as published, to a metre
    EXPECT_NEAR(r.reports[0].lat_deg, 40.68454, 1e-5);
    EXPECT_NEAR(*r.reports[0].sog_kn, 0.1, 1e-9);
    EXPECT_NEAR(*r.reports[0].cog_deg, 79.6, 1e-9);
    EXPECT_FALSE(r.reports[0].heading_deg);
}

TEST(Ais, ProjectionRoundTripsWithinAMillimetreAndKeepsDistances) {
    const ais::Projection p(50.72, -1.2);
    for (double lat = 50.4; lat <= 51.0; lat += 0.05) {
        for (double lon = -1.7; lon <= -0.7; lon += 0.05) {
            const Vec2 x = p.to_local(lat, lon);
            const auto [la, lo] = p.to_geo(x);
            const Vec2 back = p.to_local(la, lo);
            EXPECT_LT(distance(x, back), 1e-3) << lat << ", " << lon;
        }
    }
    // A minute of latitude at 50.7°N is 1,854.05 m on WGS84, a minute of longitude 1,176.99 m.
    EXPECT_NEAR(p.to_local(50.72 + 1.0 / 60.0, -1.2).y_m, 1854.05, 0.05);
    EXPECT_NEAR(p.to_local(50.72, -1.2 + 1.0 / 60.0).x_m, 1176.99, 0.05);
}

ais::Report report(double t, std::uint32_t mmsi, double lat, double lon, double sog, double cog) {
    ais::Report r;
    r.time_s = t;
    r.mmsi = mmsi;
    r.lat_deg = lat;
    r.lon_deg = lon;
    r.sog_kn = sog;
    r.cog_deg = cog;
    return r;
}

TEST(Ais, TracksInterpolateAndRejectAWildReport) {
    ais::Recording rec;
    const double north = 1.0 / 60.0 / 10.0;  // a tenth of a minute of latitude, ~185 m
    rec.reports = {report(0, 7, 50.0, -1.0, 10, 0), report(10, 7, 50.0 + north, -1.0, 10, 0),
                   report(15, 7, 50.0, 54.8, 10, 0),  // the Solent file's outlier: 56° east, 5 s later
                   report(20, 7, 50.0 + 2 * north, -1.0, 12, 90)};
    const ais::Projection p(50.0, -1.0);
    const ais::Tracks tracks(rec, p);
    EXPECT_EQ(tracks.outliers(), 1U);
    std::vector<ais::Sample> s;
    tracks.sample(5.0, s);
    ASSERT_EQ(s.size(), 1U);
    EXPECT_NEAR(s[0].position.y_m, p.to_local(50.0 + north / 2, -1.0).y_m, 1e-3);
    EXPECT_NEAR(s[0].position.x_m, 0.0, 1e-6);
    tracks.sample(15.0, s);
    ASSERT_EQ(s.size(), 1U);
    EXPECT_NEAR(s[0].speed_mps, 11.0 * 1852.0 / 3600.0, 1e-9) << "halfway from 10 to 12 knots";
    EXPECT_NEAR(s[0].heading_rad, deg_to_rad(45.0), 1e-9) << "halfway from north to east";
    tracks.sample(-1.0, s);
    EXPECT_TRUE(s.empty()) << "before its first report";
    tracks.sample(40.0, s);
    ASSERT_EQ(s.size(), 1U) << "dead-reckoned for 30 s after its last report";
    EXPECT_NEAR(s[0].position.x_m, 20.0 * 12.0 * 1852.0 / 3600.0, 1e-6);
    tracks.sample(51.0, s);
    EXPECT_TRUE(s.empty()) << "gone after 30 s";
}

TEST(Ais, AWildFirstReportIsRejectedToo) {
    ais::Recording rec;
    rec.reports = {report(0, 9, 10.0, 10.0, 0, 0), report(10, 9, 50.0, -1.0, 0, 0), report(20, 9, 50.0, -1.0, 0, 0)};
    const ais::Tracks tracks(rec, ais::Projection(50.0, -1.0));
    EXPECT_EQ(tracks.outliers(), 1U);
    std::vector<ais::Sample> s;
    tracks.sample(5.0, s);
    EXPECT_TRUE(s.empty()) << "the vessel begins at its first plausible report";
}

TEST(Ais, TheSolentRecordingReads) {
    const auto path = std::filesystem::path(NAVINT_SOURCE_DIR) / "scenarios" / "ais" / "solent_2016-01-12.csv";
    const ais::Recording rec = ais::read_file(path);
    EXPECT_EQ(rec.reports.size(), 18623U);
    EXPECT_EQ(rec.stats.bad, 0U);
    const auto [lat, lon] = ais::centre_of(rec);
    const ais::Tracks tracks(rec, ais::Projection(lat, lon));
    EXPECT_EQ(tracks.vessels().size(), 91U);
    EXPECT_EQ(tracks.outliers(), 1U) << "the one report at 54.8° east";
    EXPECT_EQ(tracks.duplicates(), 3U) << "three reports received twice";
    EXPECT_NEAR(tracks.end_s() - tracks.start_s(), 84.5 * 60.0, 1.0);
}

}  // namespace
}  // namespace navint

namespace navint {
namespace {

// Two encounters of the Solent recording checked by hand against its rows.
TEST(AisEval, HandCheckedEncountersOfTheSolent) {
    const Scenario s = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "solent.json");
    const sim::AisWorld world(s);
    const double t0 = world.tracks().start_s();
    const auto passes = tools::find_close_passes(world.tracks(), t0, t0 + 1500.0);
    std::vector<ais::Sample> before;
    auto judge = [&](const tools::ClosePass& p, bool a_acts) {
        world.tracks().sample(t0 + p.time_s - 60.0, before);
        const auto at = [&](std::uint32_t id) {
            return *std::find_if(before.begin(), before.end(), [id](const ais::Sample& x) { return x.mmsi == id; });
        };
        const ais::Sample a = at(p.a), b = at(p.b);
        return a_acts ? tools::geometric_truth(p.state_a, p.state_b, a.position, b.position, b.heading_rad)
                      : tools::geometric_truth(p.state_b, p.state_a, b.position, a.position, a.heading_rad);
    };
    auto find = [&](std::uint32_t a, std::uint32_t b, double near_s) -> const tools::ClosePass* {
        for (const auto& p : passes) {
            if (p.a == a && p.b == b && std::abs(p.time_s - near_s) < 30.0) return &p;
        }
        return nullptr;
    };
    // 13:04:35 UTC: a fast ferry northbound (course 329°, 20.9 kn) meets a ship southbound (158°,
    // 5.5 kn) off Portsmouth, 61 m apart: each passes the other.
    const tools::ClosePass* head_on = find(235061621U, 235070762U, 144.0);
    ASSERT_NE(head_on, nullptr);
    EXPECT_LT(head_on->distance_m, 100.0);
    EXPECT_EQ(judge(*head_on, true), Intention::pass);
    EXPECT_EQ(judge(*head_on, false), Intention::pass);
    // 13:24:31: both north-west into Portsmouth Harbour (320° at 7.3 kn, 318° at 6.3 kn), 235070762
    // astern of 235072757: it follows; the one ahead does nothing to the one behind.
    const tools::ClosePass* in_line = find(235070762U, 235072757U, 1340.0);
    ASSERT_NE(in_line, nullptr);
    EXPECT_EQ(judge(*in_line, true), Intention::follow);
    EXPECT_EQ(judge(*in_line, false), std::nullopt);
}

// The recognizer's call for a direction is what it recognized most often in the minute before the
// closest approach; what came earlier or after is not counted.
TEST(AisEval, TheCallIsWhatWasRecognizedMostOftenInTheMinuteBefore) {
    const Scenario s = load_scenario(std::filesystem::path(NAVINT_SCENARIOS_DIR) / "solent.json");
    const sim::AisWorld world(s);
    const std::uint32_t ferry = 235061621U, ship = 235070762U;  // the head-on pass at ~144 s
    const auto cpa = [&] {
        for (const auto& p :
             tools::find_close_passes(world.tracks(), world.tracks().start_s(), world.tracks().start_s() + 170.0))
            if (p.a == ferry && p.b == ship) return p.time_s;
        return -1.0;
    }();
    ASSERT_GT(cpa, 60.0);
    tools::PairCalls calls;
    // The ferry: pass twice and overtake once in the minute, follow before it and after it.
    calls[{ferry, ship}] = {{cpa - 90, Intention::follow}, {cpa - 80, Intention::follow},
                            {cpa - 50, Intention::pass},   {cpa - 30, Intention::overtake},
                            {cpa - 10, Intention::pass},   {cpa + 2, Intention::follow},
                            {cpa + 4, Intention::follow}};
    // The ship: overtake the most often in the minute.
    calls[{ship, ferry}] = {{cpa - 40, Intention::overtake}, {cpa - 20, Intention::overtake}, {cpa, Intention::pass}};
    const auto j = tools::judge_encounters(world.tracks(), world.tracks().start_s(), 170.0, calls);
    const auto it = std::find_if(j.passes.begin(), j.passes.end(),
                                 [&](const tools::JudgedPass& p) { return p.pass.a == ferry && p.pass.b == ship; });
    ASSERT_NE(it, j.passes.end());
    EXPECT_EQ(it->a_to_b.truth, Intention::pass);
    EXPECT_EQ(it->a_to_b.recognized, Intention::pass);
    EXPECT_EQ(it->b_to_a.truth, Intention::pass);
    EXPECT_EQ(it->b_to_a.recognized, Intention::overtake);
    // No other pair has a call: each other judged direction counts as recognized "none".
    EXPECT_EQ(j.agreed, 1);
    EXPECT_EQ(j.confusion.at("pass").at("pass"), 1);
    EXPECT_EQ(j.confusion.at("pass").at("overtake"), 1);
    EXPECT_EQ(j.confusion.at("pass").at("none"), j.judged - 2);
    EXPECT_NEAR(j.agreement_percent(), 100.0 / j.judged, 1e-9);
}

}  // namespace
}  // namespace navint
