add_executable(navint_unit_tests
  test_geometry.cpp
  test_scenario.cpp
  test_world.cpp
  test_dds_config.cpp
  test_behaviours.cpp
  test_generators.cpp
  test_complex_scenarios.cpp
  test_lowlevel.cpp
  test_visibility.cpp
  test_activation.cpp
  test_groups.cpp
  test_hiding.cpp
  test_planner.cpp
  test_highlevel.cpp
  test_spy.cpp
  test_mcap.cpp
  test_run_report.cpp
  test_shards.cpp
  test_ais.cpp
  test_app.cpp
  test_helper_pool.cpp
  test_perception.cpp)
target_link_libraries(navint_unit_tests PRIVATE navint::planner_engine navint::visibility_engine navint::kernels navint::perception navint::controller navint::common navint::sim_engine navint::dds navint_tools GTest::gtest_main)
target_compile_definitions(navint_unit_tests PRIVATE
  NAVINT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  NAVINT_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  NAVINT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(navint_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
navint_strict(navint_unit_tests)
# A watchdog per test: a hung test fails instead of stalling CI. Sanitized Debug builds run the
# training and evaluation tests some ten times slower.
if(NAVINT_SANITIZE)
  set(NAVINT_UNIT_TIMEOUT 900)
else()
  set(NAVINT_UNIT_TIMEOUT 600)  # the training test draws every run under three sensors: 200-250 s on two cores
endif()
gtest_discover_tests(navint_unit_tests PROPERTIES TIMEOUT ${NAVINT_UNIT_TIMEOUT} LABELS unit DISCOVERY_TIMEOUT 60)

# The recognition cores alone (navint::kernels and navint::common, no DDS): small enough to carry to
# a GPU host with its few shared libraries, where the CUDA parity tests run.
add_executable(navint_kernel_tests test_hmm.cpp test_cuda_core.cpp)
target_link_libraries(navint_kernel_tests PRIVATE navint::kernels navint::common GTest::gtest_main)
target_include_directories(navint_kernel_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
navint_strict(navint_kernel_tests)
gtest_discover_tests(navint_kernel_tests PROPERTIES TIMEOUT ${NAVINT_UNIT_TIMEOUT} LABELS unit DISCOVERY_TIMEOUT 60)
