# libFuzzer targets (clang, NAVINT_FUZZ=ON: everything built with address, undefined and the fuzzer's
# coverage instrumentation). Each runs from its committed seed corpus (corpus/<target>/) for a bounded
# time as a ctest test labelled "fuzz"; a crash leaves its input in the build folder.
set(NAVINT_FUZZ_SECONDS 60 CACHE STRING "How long each fuzz test runs")

function(navint_fuzzer name source)
  add_executable(${name} ${source})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
  navint_strict(${name})
  set(_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus_${name})
  add_test(NAME fuzz.${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0
                   UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
                   ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${_corpus} ${NAVINT_FUZZ_SECONDS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  add_dependencies(navint_fuzzers ${name})
endfunction()

add_custom_target(navint_fuzzers)
navint_fuzzer(fuzz_scenario fuzz_json_loaders.cpp navint::planner_engine)
target_compile_definitions(fuzz_scenario PRIVATE NAVINT_FUZZ_TARGET=1)
navint_fuzzer(fuzz_models fuzz_json_loaders.cpp navint::planner_engine)
target_compile_definitions(fuzz_models PRIVATE NAVINT_FUZZ_TARGET=2)
navint_fuzzer(fuzz_networks fuzz_json_loaders.cpp navint::planner_engine)
target_compile_definitions(fuzz_networks PRIVATE NAVINT_FUZZ_TARGET=3)
navint_fuzzer(fuzz_samples fuzz_samples.cpp navint::dds)
navint_fuzzer(fuzz_ais fuzz_ais.cpp navint::common)

# The seed maker for fuzz_samples (not part of the tests; see make_seeds.cpp).
add_executable(navint_make_fuzz_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(navint_make_fuzz_seeds PRIVATE navint::dds)
