# The plan recognizer: spreading-activation networks (no DDS). The service arrives with the rest of
# issue 7.
add_library(navint_planner_engine STATIC src/activation.cpp src/evidence.cpp src/groups.cpp)
add_library(navint::planner_engine ALIAS navint_planner_engine)
target_include_directories(navint_planner_engine PUBLIC include)
target_link_libraries(navint_planner_engine PUBLIC navint::common)
navint_strict(navint_planner_engine)
