#pragma once
// The implementations behind make_core(). Private to kernels/.

#include "navint/kernels/recognizer.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

namespace navint::kernels {

std::unique_ptr<RecognitionCore> make_serial_core(const ModelSet& models);
std::unique_ptr<RecognitionCore> make_cpu_core(const ModelSet& models);

/// step_listed()'s refusal of a pair index not below the core's pairs (every core's words).
std::invalid_argument listed_pair_out_of_range(std::uint32_t pair, std::size_t pairs);

#if defined(NAVINT_WITH_CUDA)
/// Defined in cuda/cuda_core.cu.
std::unique_ptr<RecognitionCore> make_cuda_core(const ModelSet& models);
/// Whether a CUDA device answers; `why` says why not.
bool cuda_device_present(std::string* why);
CudaDeviceInfo measure_cuda_device();
/// The current device's name, PCI bus id and memory (CudaDeviceInfo without the bandwidth).
CudaDeviceInfo identify_cuda_device();
#endif

}  // namespace navint::kernels
