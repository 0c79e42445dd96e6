# The simulation engine, without DDS (used by the service, the benchmark and evaluation).
add_library(navint_sim_engine STATIC src/ais_world.cpp src/runner.cpp src/world.cpp)
add_library(navint::sim_engine ALIAS navint_sim_engine)
target_include_directories(navint_sim_engine PUBLIC include)
target_link_libraries(navint_sim_engine PUBLIC navint::common navint::behaviours PRIVATE PkgConfig::BULLET)
navint_strict(navint_sim_engine)

# The simulator service component.
add_library(navint_simulator STATIC src/simulator_service.cpp)
add_library(navint::simulator ALIAS navint_simulator)
target_include_directories(navint_simulator PUBLIC include)
target_link_libraries(navint_simulator PUBLIC navint::sim_engine PRIVATE navint::dds)
navint_strict(navint_simulator)

add_executable(navint-simulator src/main.cpp)
target_link_libraries(navint-simulator PRIVATE navint::simulator navint::dds CLI11::CLI11)
navint_strict(navint-simulator)
