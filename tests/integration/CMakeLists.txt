add_executable(navint_integration_tests test_simulator_dds.cpp test_security.cpp test_watchdog.cpp test_lockstep.cpp test_profiles.cpp test_participant_ids.cpp)
target_link_libraries(navint_integration_tests PRIVATE navint::planner navint::visibility navint::recognizer navint::controller navint::simulator navint::dds GTest::gtest_main)
target_compile_definitions(navint_integration_tests PRIVATE NAVINT_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios"
  NAVINT_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy" NAVINT_PLANNER_BIN="$<TARGET_FILE:navint-planner>")
add_dependencies(navint_integration_tests navint-planner)  # test_participant_ids.cpp kills one
target_include_directories(navint_integration_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
navint_strict(navint_integration_tests)
gtest_discover_tests(navint_integration_tests PROPERTIES TIMEOUT 120 LABELS integration DISCOVERY_TIMEOUT 60)
