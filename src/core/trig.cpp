#include "core/trig.h"

#include <math.h>

#include <cstring>

#ifdef QSCOPE_HAVE_SLEEF
#include <immintrin.h>
#include <sleef.h>
#endif

namespace qscope {

bool HasSimdTrig() {
#ifdef QSCOPE_HAVE_SLEEF
  return true;
#else
  return false;
#endif
}

const char* TrigModeName(TrigMode mode) { return mode == TrigMode::kSimd ? "simd" : "exact"; }

bool ParseTrigMode(const char* name, TrigMode* out) {
  if (std::strcmp(name, "exact") == 0) {
    *out = TrigMode::kExact;
    return true;
  }
  if (std::strcmp(name, "simd") == 0) {
    *out = TrigMode::kSimd;
    return true;
  }
  return false;
}

namespace {

void SinCosExact(int n, const double* theta, double* s, double* c) {
  for (int i = 0; i < n; ++i) ::sincos(theta[i], &s[i], &c[i]);
}

#ifdef QSCOPE_HAVE_SLEEF
void SinCosSimd(int n, const double* theta, double* s, double* c) {
  int i = 0;
#if defined(__AVX512F__)
  for (; i + 8 <= n; i += 8) {
    const Sleef___m512d_2 r = Sleef_sincosd8_u10(_mm512_loadu_pd(theta + i));
    _mm512_storeu_pd(s + i, r.x);
    _mm512_storeu_pd(c + i, r.y);
  }
#elif defined(__AVX2__)
  for (; i + 4 <= n; i += 4) {
    const Sleef___m256d_2 r = Sleef_sincosd4_u10(_mm256_loadu_pd(theta + i));
    _mm256_storeu_pd(s + i, r.x);
    _mm256_storeu_pd(c + i, r.y);
  }
#endif
  for (; i < n; ++i) {
    const Sleef_double2 r = Sleef_sincos_u10(theta[i]);
    s[i] = r.x;
    c[i] = r.y;
  }
}
#endif

}  // namespace

void SinCosBatch(TrigMode mode, int n, const double* theta, double* sin_out, double* cos_out) {
#ifdef QSCOPE_HAVE_SLEEF
  if (mode == TrigMode::kSimd) {
    SinCosSimd(n, theta, sin_out, cos_out);
    return;
  }
#else
  (void)mode;
#endif
  SinCosExact(n, theta, sin_out, cos_out);
}

}  // namespace qscope
