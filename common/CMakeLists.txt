# navint::common: geometry, errors, logging, file formats (scenario), strict JSON reading.
add_library(navint_common STATIC
  src/app.cpp
  src/error.cpp
  src/geometry.cpp
  src/helper_pool.cpp
  src/intention.cpp
  src/json_reader.cpp
  src/logging.cpp
  src/mcap.cpp
  src/model.cpp
  src/scenario.cpp
  src/ais.cpp)
add_library(navint::common ALIAS navint_common)
target_include_directories(navint_common PUBLIC include)
target_link_libraries(navint_common PUBLIC nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
navint_strict(navint_common)

# navint::dds: the DDS layer (participant, QoS profiles, typed writers/readers, checking helper).
# The only part of common/ whose headers expose Fast DDS types.
add_library(navint_dds STATIC
  src/dds/check.cpp
  src/dds/frame_worker.cpp
  src/dds/faults.cpp
  src/dds/lockstep.cpp
  src/dds/participant.cpp
  src/dds/qos.cpp
  src/dds/sample_json.cpp
  src/dds/spy.cpp)
add_library(navint::dds ALIAS navint_dds)
target_include_directories(navint_dds PUBLIC include)
target_link_libraries(navint_dds PUBLIC navint::common navint::msg fastrtps fastcdr PRIVATE tinyxml2::tinyxml2)
navint_strict(navint_dds)

# navint::behaviours: what ships act out (approach, pass, ... hide, loiter) and the Director that runs
# a scenario's behaviour orders and keeps the ground-truth labels. No DDS.
add_library(navint_behaviours STATIC src/behaviours/behaviours.cpp)
add_library(navint::behaviours ALIAS navint_behaviours)
target_include_directories(navint_behaviours PUBLIC include)
target_link_libraries(navint_behaviours PUBLIC navint::common)
navint_strict(navint_behaviours)
