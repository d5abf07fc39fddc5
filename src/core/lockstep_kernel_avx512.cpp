// The AVX-512 fit-kernel backend (5 inputs): the arithmetic of lockstep_kernel.h with one
// register per 16 hidden units. Built only when the compiler targets AVX-512F (-march=native
// on such a CPU); otherwise these entry points throw and DefaultFitBackend never picks them.
//
// Both phases walk the batch's rows once per pair of 16-unit blocks, with the pair's weights
// (forward) or gradient sums (backward) held in registers across the rows:
//   forward   10 FMA + 2 max + 2 FMA per row and pair; inputs broadcast from the row
//   backward  12 masked adds (on the FP add pipes) + 2 FMA + 2 compares per row and pair
// The batch's input rows are gathered from x once per step into a packed copy (xrows), which
// the forward passes and the dout x products then read in order from L1.
#include <algorithm>
#include <stdexcept>

#include "core/lockstep_kernel.h"

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace qscope {

bool HaveAvx512FitBackend() {
#if defined(__AVX512F__)
  return true;
#else
  return false;
#endif
}

namespace fit_avx512 {

#if defined(__AVX512F__)
namespace {

constexpr int kIn = 5;
constexpr int kL = kFitLanes;
// Both per-row records are 8 floats here (inputs + 1 <= 8): xrows (x_0..x_4, zeros) and dxd
// (dout x_0..dout x_4, dout), so one register holds two rows.
constexpr int kRow = FitKernelNet::kXRowStride;
static_assert(kRow == 8 && kRow <= FitKernelNet::kDxdStride && kIn + 1 <= kRow);

// The n input rows picked by cols, packed in order into xrows (kRow floats each): each phase
// then reads them from L1 in sequence instead of gathering columns of x again.
void PackRows(const float* x, const int* cols, int n, float* xrows) {
  const __m256i first5 = _mm256_setr_epi32(-1, -1, -1, -1, -1, 0, 0, 0);
  for (int r = 0; r < n; ++r) {
    // the 5 inputs of the column (a masked load never reads past them)
    _mm256_store_ps(xrows + static_cast<ptrdiff_t>(r) * kRow,
                    _mm256_maskload_ps(x + static_cast<ptrdiff_t>(cols[r]) * kIn, first5));
  }
}

// Phase 1 for the blocks [b, b + kBlocks) (kBlocks 1 or 2): activations (kStoreAct) and the
// per-lane output sums of n rows; kFirst when b == 0 (the sums start with a product).
template <int kBlocks, bool kStoreAct, bool kFirst>
void ForwardBlocks(const FitKernelNet::View& v, int b, const float* xrows, int n, float* act,
                   float* lane_out) {
  const int hp = v.blocks * kL;
  const float* w1 = v.params;
  const float* b1 = w1 + kIn * hp;
  const float* w2 = b1 + hp;
  __m512 w[kBlocks][kIn], bias[kBlocks], out_w[kBlocks];
  for (int k = 0; k < kBlocks; ++k) {
    const int j = (b + k) * kL;
    for (int i = 0; i < kIn; ++i) w[k][i] = _mm512_load_ps(w1 + i * hp + j);
    bias[k] = _mm512_load_ps(b1 + j);
    out_w[k] = _mm512_load_ps(w2 + j);
  }
  const __m512 zero = _mm512_setzero_ps();
  for (int r = 0; r < n; ++r) {
    const float* x = xrows + static_cast<ptrdiff_t>(r) * kRow;
    __m512 xb[kIn];
    for (int i = 0; i < kIn; ++i) xb[i] = _mm512_set1_ps(x[i]);
    __m512 a[kBlocks];
    for (int k = 0; k < kBlocks; ++k) {
      __m512 p = _mm512_fmadd_ps(w[k][0], xb[0], bias[k]);
      for (int i = 1; i < kIn; ++i) p = _mm512_fmadd_ps(w[k][i], xb[i], p);
      a[k] = _mm512_max_ps(p, zero);  // p > 0 ? p : 0
      if constexpr (kStoreAct) {
        _mm512_store_ps(act + static_cast<ptrdiff_t>(r) * hp + (b + k) * kL, a[k]);
      }
    }
    float* o = lane_out + r * kL;
    __m512 s =
        kFirst ? _mm512_mul_ps(out_w[0], a[0]) : _mm512_fmadd_ps(out_w[0], a[0], _mm512_load_ps(o));
    for (int k = 1; k < kBlocks; ++k) s = _mm512_fmadd_ps(out_w[k], a[k], s);
    _mm512_store_ps(o, s);
  }
}

template <bool kStoreAct>
void ForwardLanes(const FitKernelNet::View& v, const float* xrows, int n, float* act,
                  float* lane_out) {
  int b = 0;
  if (v.blocks >= 2) {
    ForwardBlocks<2, kStoreAct, true>(v, 0, xrows, n, act, lane_out);
    b = 2;
  } else {
    ForwardBlocks<1, kStoreAct, true>(v, 0, xrows, n, act, lane_out);
    b = 1;
  }
  for (; b + 2 <= v.blocks; b += 2)
    ForwardBlocks<2, kStoreAct, false>(v, b, xrows, n, act, lane_out);
  if (b < v.blocks) ForwardBlocks<1, kStoreAct, false>(v, b, xrows, n, act, lane_out);
}

// GCC 12's unmasked shuffles and permutes start from _mm512_undefined_ps(), which -Wall
// reports as uninitialised (fixed in GCC 13); the all-lanes zero-masked forms are the same
// instructions without it.
constexpr __mmask16 kAll = 0xFFFF;
template <int kImm>
inline __m512 Shuffle128(__m512 a, __m512 b) {  // 128-bit chunks: 2 of a, then 2 of b
  return _mm512_maskz_shuffle_f32x4(kAll, a, b, kImm);
}
template <int kImm>
inline __m512 ShuffleInChunks(__m512 a, __m512 b) {  // in each chunk: 2 lanes of a, 2 of b
  return _mm512_maskz_shuffle_ps(kAll, a, b, kImm);
}

// TreeSum16 of 16 consecutive rows of lane sums, in row order: lanes paired (l, l+8) by
// 128-bit shuffles, (l, l+4) likewise, (l, l+2) and (l, l+1) within 128-bit chunks.
inline __m512 TreeSum16Rows(const float* lane_out) {
  __m512 t[8], u[4], w[2];
  for (int k = 0; k < 8; ++k) {
    const __m512 a = _mm512_load_ps(lane_out + (2 * k) * kL);
    const __m512 c = _mm512_load_ps(lane_out + (2 * k + 1) * kL);
    t[k] = _mm512_add_ps(Shuffle128<0x44>(a, c), Shuffle128<0xEE>(a, c));
  }
  for (int k = 0; k < 4; ++k) {
    u[k] = _mm512_add_ps(Shuffle128<0x88>(t[2 * k], t[2 * k + 1]),
                         Shuffle128<0xDD>(t[2 * k], t[2 * k + 1]));
  }
  for (int k = 0; k < 2; ++k) {
    w[k] = _mm512_add_ps(ShuffleInChunks<0x44>(u[2 * k], u[2 * k + 1]),
                         ShuffleInChunks<0xEE>(u[2 * k], u[2 * k + 1]));
  }
  const __m512 f =
      _mm512_add_ps(ShuffleInChunks<0x88>(w[0], w[1]), ShuffleInChunks<0xDD>(w[0], w[1]));
  // lane 4c + q of f holds row c + 4q
  const __m512i order = _mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15);
  return _mm512_maskz_permutexvar_ps(kAll, order, f);
}

inline __mmask16 TailMask(int rows) {
  return rows >= kL ? static_cast<__mmask16>(0xFFFF) : static_cast<__mmask16>((1u << rows) - 1);
}

float OutputB2(const FitKernelNet::View& v) { return v.params[(kIn + 2) * v.blocks * kL]; }

// s + t where `on`, s elsewhere. The first kFmaSums of the six sums per block go through the
// FMA pipes as fma(t, 1, s), which rounds exactly as s + t, so the FP add pipes and the FMA
// pipes share phase 2 (2 measured best on Zen 5: 6.7 vs 7.4 TSC ticks per row with 0).
constexpr int kFmaSums = 2;
template <int kSlot>
inline __m512 MaskedAccumulate(__m512 s, __mmask16 on, __m512 t, __m512 one) {
  if constexpr (kSlot < kFmaSums) {
    return _mm512_mask3_fmadd_ps(t, one, s, on);
  } else {
    return _mm512_mask_add_ps(s, on, s, t);
  }
}

// Phase 2 for the blocks [b, b + kBlocks): gradient sums over the m rows, then the gradient.
template <int kBlocks>
void BackwardBlocks(const FitKernelNet::View& v, int b, int m) {
  const int hp = v.blocks * kL;
  __m512 s[kBlocks][kIn], sb[kBlocks], g2[kBlocks];
  for (int k = 0; k < kBlocks; ++k) {
    for (int i = 0; i < kIn; ++i) s[k][i] = _mm512_setzero_ps();
    sb[k] = g2[k] = _mm512_setzero_ps();
  }
  const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f);
  for (int r = 0; r < m; ++r) {
    const float* a_row = v.act + static_cast<ptrdiff_t>(r) * hp + b * kL;
    const float* dd = v.dxd + static_cast<ptrdiff_t>(r) * kRow;
    const __m512 dout = _mm512_set1_ps(dd[kIn]);
    __m512 dx[kIn];
    for (int i = 0; i < kIn; ++i) dx[i] = _mm512_set1_ps(dd[i]);
    for (int k = 0; k < kBlocks; ++k) {
      const __m512 a = _mm512_load_ps(a_row + k * kL);
      const __mmask16 on = _mm512_cmp_ps_mask(a, zero, _CMP_GT_OQ);
      g2[k] = _mm512_fmadd_ps(a, dout, g2[k]);
      sb[k] = MaskedAccumulate<0>(sb[k], on, dout, one);
      s[k][0] = MaskedAccumulate<1>(s[k][0], on, dx[0], one);
      s[k][1] = MaskedAccumulate<2>(s[k][1], on, dx[1], one);
      s[k][2] = MaskedAccumulate<3>(s[k][2], on, dx[2], one);
      s[k][3] = MaskedAccumulate<4>(s[k][3], on, dx[3], one);
      s[k][4] = MaskedAccumulate<5>(s[k][4], on, dx[4], one);
    }
  }
  const float* w2 = v.params + (kIn + 1) * hp;
  float* g_w1 = v.grad;
  float* g_b1 = g_w1 + kIn * hp;
  float* g_w2 = g_b1 + hp;
  for (int k = 0; k < kBlocks; ++k) {
    const int j = (b + k) * kL;
    const __m512 out_w = _mm512_load_ps(w2 + j);
    for (int i = 0; i < kIn; ++i) _mm512_store_ps(g_w1 + i * hp + j, _mm512_mul_ps(out_w, s[k][i]));
    _mm512_store_ps(g_b1 + j, _mm512_mul_ps(out_w, sb[k]));
    _mm512_store_ps(g_w2 + j, g2[k]);
  }
}

}  // namespace

void Forward(const FitKernelNet::View& v, const float* x, const int* cols, int n, float* out) {
  const __m512 b2 = _mm512_set1_ps(OutputB2(v));
  for (int c = 0; c < n; c += FitKernelNet::kForwardChunk) {
    const int m = std::min(FitKernelNet::kForwardChunk, n - c);
    PackRows(x, cols + c, m, v.xrows);
    ForwardLanes<false>(v, v.xrows, m, nullptr, v.lane_out);
    for (int g = 0; g < m; g += kL) {
      const __m512 q = _mm512_add_ps(TreeSum16Rows(v.lane_out + g * kL), b2);
      _mm512_mask_storeu_ps(out + c + g, TailMask(m - g), q);
    }
  }
}

double Gradient(const FitKernelNet::View& v, const float* x, const int* cols, const float* y,
                int m) {
  PackRows(x, cols, m, v.xrows);
  ForwardLanes<true>(v, v.xrows, m, v.act, v.lane_out);
  const __m512 b2 = _mm512_set1_ps(OutputB2(v));
  const __m512 scale = _mm512_set1_ps(2.0f / static_cast<float>(m));
  __m512 sq = _mm512_setzero_ps(), db2 = _mm512_setzero_ps();
  // per pair of rows (2k, 2k + 1) of a group: dout of row 2k in lanes 0..7, of 2k + 1 in 8..15
  // (a permute in registers: no round trip of dout through memory)
  const __m512i pair_lanes = _mm512_setr_epi32(0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1);
  constexpr __mmask16 kDoutLanes = (1 << kIn) | (1 << (kRow + kIn));
  for (int g = 0; g < m; g += kL) {
    const __mmask16 live = TailMask(m - g);
    const __m512 q = _mm512_add_ps(TreeSum16Rows(v.lane_out + g * kL), b2);
    const __m512 d = _mm512_sub_ps(q, _mm512_maskz_loadu_ps(live, y + g));
    const __m512 dz = _mm512_maskz_mul_ps(live, d, scale);
    sq = _mm512_mask3_fmadd_ps(d, d, sq, live);
    db2 = _mm512_mask_add_ps(db2, live, db2, dz);
    const int rows_here = std::min(kL, m - g);
    for (int k = 0; 2 * k < rows_here; ++k) {
      const ptrdiff_t r = g + 2 * k;
      const __m512 dk = _mm512_maskz_permutexvar_ps(
          kAll, _mm512_add_epi32(_mm512_set1_epi32(2 * k), pair_lanes), dz);
      // dout x_i in lanes 0..4, dout itself in lane 5 (8..12 and 13 for the second row)
      const __m512 xr = _mm512_load_ps(v.xrows + r * kRow);
      _mm512_store_ps(v.dxd + r * kRow,
                      _mm512_mask_blend_ps(kDoutLanes, _mm512_mul_ps(xr, dk), dk));
    }
  }
  int b = 0;
  for (; b + 2 <= v.blocks; b += 2) BackwardBlocks<2>(v, b, m);
  if (b < v.blocks) BackwardBlocks<1>(v, b, m);
  // g_b2 = TreeSum16 of the per-lane sums, pairing (l, l+8), (l, l+4), (l, l+2), (l, l+1)
  alignas(64) float lanes[kL];
  _mm512_store_ps(lanes, db2);
  float s8[8], s4[4];
  for (int l = 0; l < 8; ++l) s8[l] = lanes[l] + lanes[l + 8];
  for (int l = 0; l < 4; ++l) s4[l] = s8[l] + s8[l + 4];
  v.grad[(kIn + 2) * v.blocks * kL] = (s4[0] + s4[2]) + (s4[1] + s4[3]);
  alignas(64) float sq_lanes[kL];
  _mm512_store_ps(sq_lanes, sq);
  double loss = 0;
  for (int l = 0; l < kL; ++l) loss += static_cast<double>(sq_lanes[l]);
  return loss;
}

void Adam(const FitKernelNet::View& v, const AdamStepConstants& c) {
  const __m512 lr = _mm512_set1_ps(c.lr_t), b1 = _mm512_set1_ps(c.beta1),
               omb1 = _mm512_set1_ps(c.one_minus_beta1), b2 = _mm512_set1_ps(c.beta2),
               omb2 = _mm512_set1_ps(c.one_minus_beta2), eps = _mm512_set1_ps(c.epsilon);
  auto update = [&](int k) {
    const __m512 g = _mm512_load_ps(v.grad + k);
    const __m512 mo = _mm512_fmadd_ps(b1, _mm512_load_ps(v.adam_m + k), _mm512_mul_ps(omb1, g));
    const __m512 ve =
        _mm512_fmadd_ps(b2, _mm512_load_ps(v.adam_v + k), _mm512_mul_ps(omb2, _mm512_mul_ps(g, g)));
    _mm512_store_ps(v.adam_m + k, mo);
    _mm512_store_ps(v.adam_v + k, ve);
    const __m512 step =
        _mm512_div_ps(_mm512_mul_ps(lr, mo), _mm512_add_ps(_mm512_maskz_sqrt_ps(kAll, ve), eps));
    _mm512_store_ps(v.params + k, _mm512_sub_ps(_mm512_load_ps(v.params + k), step));
  };
  // in the order the next forward pass reads the parameters (block by block), so it can start
  // while the last blocks' square roots and divisions are still in flight
  const int hp = v.blocks * kL;
  for (int b = 0; b < v.blocks; ++b) {
    for (int row = 0; row < kIn + 2; ++row) update(row * hp + b * kL);
  }
  // b2 alone (its block's other lanes are padding, zero with a zero gradient): scalar, so the
  // divider works on one lane instead of 16
  const int k = (kIn + 2) * hp;
  const __m128 g = _mm_load_ss(v.grad + k);
  const __m128 mo = _mm_fmadd_ss(_mm_set_ss(c.beta1), _mm_load_ss(v.adam_m + k),
                                 _mm_mul_ss(_mm_set_ss(c.one_minus_beta1), g));
  const __m128 ve = _mm_fmadd_ss(_mm_set_ss(c.beta2), _mm_load_ss(v.adam_v + k),
                                 _mm_mul_ss(_mm_set_ss(c.one_minus_beta2), _mm_mul_ss(g, g)));
  _mm_store_ss(v.adam_m + k, mo);
  _mm_store_ss(v.adam_v + k, ve);
  const __m128 step = _mm_div_ss(_mm_mul_ss(_mm_set_ss(c.lr_t), mo),
                                 _mm_add_ss(_mm_sqrt_ss(ve), _mm_set_ss(c.epsilon)));
  _mm_store_ss(v.params + k, _mm_sub_ss(_mm_load_ss(v.params + k), step));
}

#else  // no AVX-512F in this build

void Forward(const FitKernelNet::View&, const float*, const int*, int, float*) {
  throw std::logic_error("fit_avx512: not built for AVX-512F");
}
double Gradient(const FitKernelNet::View&, const float*, const int*, const float*, int) {
  throw std::logic_error("fit_avx512: not built for AVX-512F");
}
void Adam(const FitKernelNet::View&, const AdamStepConstants&) {
  throw std::logic_error("fit_avx512: not built for AVX-512F");
}

#endif

}  // namespace fit_avx512
}  // namespace qscope
