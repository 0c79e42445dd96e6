cmake_minimum_required(VERSION 3.22)
project(navint VERSION 0.1.0 DESCRIPTION "Live intent recognition for ships over DDS" LANGUAGES CXX)

# ---- options -----------------------------------------------------------------------------------
option(NAVINT_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
set(NAVINT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (empty: none)")
set(NAVINT_CUDA "AUTO" CACHE STRING "Build the CUDA implementation: AUTO (when nvcc is found), ON, OFF")
set_property(CACHE NAVINT_CUDA PROPERTY STRINGS AUTO ON OFF)
option(NAVINT_BUILD_TESTS "Build the unit and integration tests" ON)
option(NAVINT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; all code with address, undefined and the fuzzer's coverage instrumentation)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
if(NAVINT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NAVINT_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  set(NAVINT_SANITIZE address,undefined)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
include(NavintWarnings)
include(NavintCuda)
include(NavintIdl)

# ---- dependencies (Debian 12 packages; README says why each is here) -----------------------------
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(tinyxml2 REQUIRED)  # Fast DDS's own XML parser (libfastrtps-dev depends on it): a profiles file's default participant profile
find_package(spdlog 1.10 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

# ---- parts ---------------------------------------------------------------------------------------
add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(kernels)
add_subdirectory(services)
add_subdirectory(tools)

if(NAVINT_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NAVINT_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

message(STATUS "navint ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}, CUDA ${NAVINT_CUDA_ENABLED}, "
               "sanitizers '${NAVINT_SANITIZE}', -Werror ${NAVINT_WERROR}")
