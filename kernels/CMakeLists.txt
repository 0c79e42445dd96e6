# navint::kernels: the recognition math, no DDS (symbolizer, HMM forward/selection, Baum-Welch and
# cross-validation) behind one interface (recognizer.hpp) with three implementations: the serial
# baseline, the batched CPU one (OpenMP) and, when NAVINT_CUDA_ENABLED, the CUDA one.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(navint_kernels STATIC
  src/cpu_core.cpp
  src/frame_recognizer.cpp
  src/hmm.cpp
  src/recognizer.cpp
  src/serial_core.cpp
  src/symbolizer.cpp)
add_library(navint::kernels ALIAS navint_kernels)
target_include_directories(navint_kernels PUBLIC include)
target_link_libraries(navint_kernels PUBLIC navint::common PRIVATE OpenMP::OpenMP_CXX)
navint_strict(navint_kernels)
# No fused multiply-adds where the source has none: the AVX2 build of the hot loop then rounds
# exactly like the baseline one, so results do not depend on the machine. And -O2 whatever the build
# type: GCC 12's -O3 code for the hot loop is 1.9x slower (100 ships: 1.10 against 0.58 ms a frame on
# 2 cores; kernels/PERF.md, 2026-12-22).
set_source_files_properties(src/cpu_core.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-O2")

if(NAVINT_CUDA_ENABLED)
  # The device code: pair_math.hpp and packed_models.hpp compiled by nvcc, the CUB library of the
  # toolkit for the compaction. Static cudart, so the binaries need only the driver on a GPU host.
  add_library(navint_kernels_cuda STATIC src/cuda/cuda_core.cu)
  target_include_directories(navint_kernels_cuda PRIVATE include src)
  target_link_libraries(navint_kernels_cuda PRIVATE navint::common CUDA::cudart_static)
  target_compile_options(navint_kernels_cuda PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr --fmad=false -Xptxas=-warn-spills -lineinfo>)
  set_target_properties(navint_kernels_cuda PROPERTIES
    CUDA_STANDARD 20 CUDA_ARCHITECTURES "${NAVINT_CUDA_ARCHITECTURES}" POSITION_INDEPENDENT_CODE ON)
  target_compile_definitions(navint_kernels PRIVATE NAVINT_WITH_CUDA)
  target_link_libraries(navint_kernels PRIVATE navint_kernels_cuda CUDA::cudart_static)
endif()
