add_executable(navint_unit_tests
  test_geometry.cpp
  test_scenario.cpp
  test_world.cpp
  test_dds_config.cpp
  test_behaviours.cpp
  test_generators.cpp
  test_complex_scenarios.cpp
  test_hmm.cpp
  test_lowlevel.cpp)
target_link_libraries(navint_unit_tests PRIVATE navint::kernels navint::controller navint::common navint::sim_engine navint::dds navint_tools GTest::gtest_main)
target_compile_definitions(navint_unit_tests PRIVATE
  NAVINT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  NAVINT_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
target_include_directories(navint_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
navint_strict(navint_unit_tests)
# A watchdog per test binary: a hung test fails instead of stalling CI.
gtest_discover_tests(navint_unit_tests PROPERTIES TIMEOUT 120 LABELS unit DISCOVERY_TIMEOUT 60)
