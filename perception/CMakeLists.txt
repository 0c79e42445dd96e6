# navint::perception: what a ship or a shore station perceives of the others. Sensor profiles and
# their simulation (AIS, radar, periodic), and the IMM tracker whose estimates the recognizer's
# evidence is computed from. No DDS, no CUDA.
add_library(navint_perception STATIC
  src/perception.cpp
  src/recording.cpp
  src/sensor.cpp
  src/tracker.cpp)
add_library(navint::perception ALIAS navint_perception)
target_include_directories(navint_perception PUBLIC include)
target_link_libraries(navint_perception PUBLIC navint::common Eigen3::Eigen)
target_compile_definitions(navint_perception PRIVATE NAVINT_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
navint_strict(navint_perception)
