# navint::kernels: the recognition math, no DDS (symbolizer, HMM forward/selection, Baum-Welch and
# cross-validation) behind one interface with a serial reference and a batched CPU implementation.
# The CUDA twin arrives with issue 5 and is built only when NAVINT_CUDA_ENABLED.
add_library(navint_kernels STATIC
  src/frame_recognizer.cpp
  src/hmm.cpp
  src/recognizer.cpp
  src/symbolizer.cpp)
add_library(navint::kernels ALIAS navint_kernels)
target_include_directories(navint_kernels PUBLIC include)
target_link_libraries(navint_kernels PUBLIC navint::common)
navint_strict(navint_kernels)
