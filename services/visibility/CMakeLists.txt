# The visibility engine (no DDS: line of sight with Bullet, tracks), the service component and its
# executable.
add_library(navint_visibility_engine STATIC src/visibility.cpp)
add_library(navint::visibility_engine ALIAS navint_visibility_engine)
target_include_directories(navint_visibility_engine PUBLIC include)
target_link_libraries(navint_visibility_engine PUBLIC navint::common PRIVATE PkgConfig::BULLET)
navint_strict(navint_visibility_engine)

add_library(navint_visibility STATIC src/visibility_service.cpp)
add_library(navint::visibility ALIAS navint_visibility)
target_include_directories(navint_visibility PUBLIC include)
target_link_libraries(navint_visibility PUBLIC navint::visibility_engine PRIVATE navint::dds)
navint_strict(navint_visibility)

add_executable(navint-visibility src/main.cpp)
target_link_libraries(navint-visibility PRIVATE navint::visibility navint::dds CLI11::CLI11)
navint_strict(navint-visibility)
