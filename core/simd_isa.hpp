#pragma once
// The instruction sets the batch kernel is compiled for, and which of them this CPU runs.
namespace droptort {

enum class SimdIsa {
    automatic,  // the best one the CPU supports
    sse2,       // the x86-64 baseline, every CPU
    avx2,
    avx512,     // AVX-512 F, DQ, VL and BW
};

const char* to_string(SimdIsa isa);
bool simd_isa_supported(SimdIsa isa);  // automatic and sse2: always
SimdIsa best_simd_isa();               // never automatic
// The lane width the batch kernel uses by default with this instruction set: the fastest
// measured on one core (core/simd_isa.cpp), 32 for all three.
int default_lanes(SimdIsa isa);

}  // namespace droptort
