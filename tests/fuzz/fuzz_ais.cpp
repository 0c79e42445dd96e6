// libFuzzer target for AIS input (navint/common/ais.hpp): any bytes as a CSV recording (first byte
// even) or as NMEA sentences (odd), then the tracks built from whatever decoded, projected around
// its centre and sampled across its span. Bad rows and sentences must be counted and skipped; a
// file may be refused with navint::Error (no usable header); nothing may crash or throw otherwise.

#include "navint/common/ais.hpp"
#include "navint/common/error.hpp"

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    std::istringstream in(std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
    try {
        const navint::ais::Recording r =
            (data[0] & 1) == 0 ? navint::ais::read_csv(in, "fuzz.csv") : navint::ais::read_nmea(in, "fuzz.nmea");
        const auto [lat, lon] = navint::ais::centre_of(r);
        const navint::ais::Tracks tracks(r, navint::ais::Projection(lat, lon));
        std::vector<navint::ais::Sample> present;
        const double span = tracks.end_s() - tracks.start_s();
        for (int i = 0; i <= 8; ++i) tracks.sample(tracks.start_s() + span * i / 8.0, present);
    } catch (const navint::Error&) {
        // Refused with a message.
    }
    return 0;
}
