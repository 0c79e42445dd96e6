// The DDS domain an integration test process runs on: one of 10–89, from the process id, so tests
// that ctest runs side by side meet no one else. Fixed domains elsewhere stay out of this range: the
// system tests use 187–199 (tests/CMakeLists.txt), `navint bench pipeline` 100–149, the user's own 0.
#pragma once

#include <unistd.h>

namespace navint::test {

inline int private_domain() { return 10 + static_cast<int>(::getpid() % 80); }

}  // namespace navint::test
