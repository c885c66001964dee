#include "core/simd_isa.hpp"

namespace droptort {

const char* to_string(SimdIsa isa) {
    switch (isa) {
        case SimdIsa::automatic: return "automatic";
        case SimdIsa::sse2: return "sse2";
        case SimdIsa::avx2: return "avx2";
        case SimdIsa::avx512: return "avx512";
    }
    return "automatic";
}

bool simd_isa_supported(SimdIsa isa) {
    // GCC's cpu detection also checks that the OS saves the vector registers (XGETBV).
    __builtin_cpu_init();
    switch (isa) {
        case SimdIsa::automatic:
        case SimdIsa::sse2: return true;
        case SimdIsa::avx2: return __builtin_cpu_supports("avx2");
        case SimdIsa::avx512:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                   __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
    }
    return false;
}

SimdIsa best_simd_isa() {
    if (simd_isa_supported(SimdIsa::avx512)) return SimdIsa::avx512;
    if (simd_isa_supported(SimdIsa::avx2)) return SimdIsa::avx2;
    return SimdIsa::sse2;
}

int default_lanes(SimdIsa) {
    // 32 for every instruction set: more lanes than vector width give each dependent chain of
    // the constraint passes several independent vectors to overlap. Measured on one core of
    // an AMD EPYC (Zen 5 class), 200 droplets, ns/point-step at 45 / 284 grains:
    //   sse2    8: 48 / 51   16: 44 / 48   32: 43 / 47
    //   avx2    8: 30 / 33   16: 21 / 24   32: 18 / 21
    //   avx512  8: 29 / 33   16: 19 / 21   32: 14 / 17
    return 32;
}

}  // namespace droptort
