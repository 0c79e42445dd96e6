# The low-level recognizer service component and its executable.
add_library(navint_recognizer STATIC src/recognizer_service.cpp)
add_library(navint::recognizer ALIAS navint_recognizer)
target_include_directories(navint_recognizer PUBLIC include)
target_link_libraries(navint_recognizer PUBLIC navint::common navint::kernels PRIVATE navint::dds)
navint_strict(navint_recognizer)

add_executable(navint-recognizer src/main.cpp)
target_link_libraries(navint-recognizer PRIVATE navint::recognizer navint::dds CLI11::CLI11)
target_compile_definitions(navint-recognizer PRIVATE NAVINT_SOURCE_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")
navint_strict(navint-recognizer)
