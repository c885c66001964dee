// The batch kernel compiled for AVX-512 (F, DQ, VL, BW): 8 doubles per vector. The instruction-set
// flags are set for this file only (core/CMakeLists.txt); see core/batch_kernel.hpp for why nothing
// else is included here.
#include <cmath>

#include "core/batch_kernel.hpp"

namespace droptort {
namespace {
#include "core/batch_kernel.inl"
}  // namespace

BatchKernel batch_kernel_avx512(int lanes) { return kernel_for_lanes(lanes); }

}  // namespace droptort
