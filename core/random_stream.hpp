#pragma once
// A reproducible random stream derived from (seed, stream index), never from thread identity.
// Counter-based (Random123 Philox4x64-10): stream k of seed s is the same sequence on any
// thread, in any order, so parallel tasks can each own one without coordination.
#include <Random123/philox.h>

#include <cstdint>

namespace droptort {

class RandomStream {
public:
    RandomStream(std::uint64_t seed, std::uint64_t stream) {
        key_ = {{seed, stream}};
        ctr_ = {{0, 0, 0, 0}};
    }

    std::uint64_t next_u64() {
        if (used_ == 4) {
            block_ = philox_(ctr_, key_);
            ctr_.incr();
            used_ = 0;
        }
        return block_.v[used_++];
    }

    // Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, bias < n / 2^64).
    std::uint64_t below(std::uint64_t n) {
        return static_cast<std::uint64_t>((static_cast<unsigned __int128>(next_u64()) * n) >> 64);
    }

private:
    r123::Philox4x64 philox_;
    r123::Philox4x64::key_type key_;
    r123::Philox4x64::ctr_type ctr_;
    r123::Philox4x64::ctr_type block_{};
    int used_ = 4;
};

}  // namespace droptort
