# The plan recognizer: spreading-activation networks, abnormal behaviours and the whole planner
# step (no DDS), the service component and its executable.
add_library(navint_planner_engine STATIC src/activation.cpp src/evidence.cpp src/groups.cpp src/hiding.cpp
    src/planner.cpp)
add_library(navint::planner_engine ALIAS navint_planner_engine)
target_include_directories(navint_planner_engine PUBLIC include)
target_link_libraries(navint_planner_engine PUBLIC navint::common PRIVATE navint::visibility_engine)
navint_strict(navint_planner_engine)

add_library(navint_planner STATIC src/planner_service.cpp)
add_library(navint::planner ALIAS navint_planner)
target_include_directories(navint_planner PUBLIC include)
target_link_libraries(navint_planner PUBLIC navint::planner_engine PRIVATE navint::dds)
navint_strict(navint_planner)

add_executable(navint-planner src/main.cpp)
target_link_libraries(navint-planner PRIVATE navint::planner navint::dds CLI11::CLI11)
target_compile_definitions(navint-planner PRIVATE NAVINT_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
navint_strict(navint-planner)
