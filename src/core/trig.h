// Batched sin/cos of the pole angle: the exact path (glibc's sincos, bit-identical to what
// Gymnasium's numpy calls) and an optional SIMD path (SLEEF, <= 1.0 ulp, not bit-identical).
// The exact path is the default and the reference; the SIMD path trades the last bit for speed
// and is tested against it (tests/core/test_trig.cpp).
#pragma once

namespace qscope {

enum class TrigMode {
  kExact,  // libm: reproduces Gymnasium to the last bit
  kSimd,   // SLEEF vector sin/cos, max error 1.0 ulp; trajectories may part near discontinuities
};

// True when this build has the SIMD path (SLEEF found at configure time).
bool HasSimdTrig();

// "exact" / "simd"; Parse returns false for anything else.
const char* TrigModeName(TrigMode mode);
bool ParseTrigMode(const char* name, TrigMode* out);

// sin_out[i] = sin(theta[i]), cos_out[i] = cos(theta[i]) for i < n. kSimd without SLEEF falls
// back to the exact path.
void SinCosBatch(TrigMode mode, int n, const double* theta, double* sin_out, double* cos_out);

}  // namespace qscope
