# The controller service component and its executable.
add_library(navint_controller STATIC src/controller_service.cpp src/policy.cpp)
add_library(navint::controller ALIAS navint_controller)
target_include_directories(navint_controller PUBLIC include)
target_link_libraries(navint_controller PUBLIC navint::common PRIVATE navint::behaviours navint::dds)
navint_strict(navint_controller)

add_executable(navint-controller src/main.cpp)
target_link_libraries(navint-controller PRIVATE navint::controller navint::dds CLI11::CLI11)
navint_strict(navint-controller)
