# The `navint` launcher and its subcommands (tools may depend on common, kernels and services).
add_library(navint_tools STATIC
  src/ais_eval.cpp
  src/ais_truth.cpp
  src/bench_pipeline.cpp
  src/bench_planner.cpp
  src/bench_recognize.cpp
  src/bench_sim.cpp
  src/bench_visibility.cpp
  src/dds_cli.cpp
  src/discovery_command.cpp
  src/generators.cpp
  src/highlevel.cpp
  src/lowlevel.cpp
  src/plan_commands.cpp
  src/report.cpp
  src/recognition_commands.cpp
  src/record_command.cpp
  src/run_command.cpp
  src/run_report.cpp
  src/scenarios_command.cpp
  src/spy_command.cpp
  src/spy_filter.cpp
  src/svg_plot.cpp
  src/view_command.cpp)
target_include_directories(navint_tools PUBLIC src)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(navint_tools PRIVATE OpenMP::OpenMP_CXX PkgConfig::HTTPLIB)
target_link_libraries(navint_tools PUBLIC navint::visibility navint::planner navint::kernels navint::perception navint::recognizer navint::controller navint::simulator navint::sim_engine navint::dds navint::common CLI11::CLI11)
target_compile_definitions(navint_tools PRIVATE NAVINT_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  NAVINT_SOURCE_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
navint_strict(navint_tools)

add_executable(navint navint/main.cpp)
target_link_libraries(navint PRIVATE navint_tools)
target_compile_definitions(navint PRIVATE NAVINT_VERSION="${PROJECT_VERSION}")
navint_strict(navint)
