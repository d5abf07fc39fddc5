// The fit kernel: one I-H-1 ReLU net's training state in a SIMD layout and the fused steps of
// its fit (forward, backward, Adam), used by the lockstep fitter (lockstep_fit.h).
//
// Layout: hidden units run across the 16 float lanes of a vector (one AVX-512 register holds
// 16 hidden units of one net), H padded to a multiple of 16 with units whose weights are zero
// and stay zero (their gradient is exactly 0, so Adam leaves them at 0). A full register for
// any number of nets, N = 1 included, and no gather across nets; every net's arithmetic is
// the same whichever nets it is fitted beside or whichever thread runs it.
//
// The arithmetic (the definition both backends implement, operation for operation; fma is
// one rounding where the CPU has FMA, a product and a sum otherwise), for a batch of m rows:
//   forward    pre_j = fma(w1[I-1][j], x[I-1], ... fma(w1[0][j], x[0], b1_j))
//              act_j = pre_j > 0 ? pre_j : 0
//              lane sums o_l = w2_l act_l, then o_l = fma(w2_j, act_j, o_l) for j = l + 16,
//              l + 32, ...; out = TreeSum16(o) + b2, pairing lanes (l, l+8), (l, l+4),
//              (l, l+2), (l, l+1)
//   loss       d_r = out_r - y_r, dout_r = d_r * (2 / m); squared errors summed per lane
//              (row r in lane r mod 16, fma) and the 16 lanes added in double
//   backward   with the batch's w2 factored out of the sums over rows (one product per weight
//              instead of one per row): dx_ri = dout_r x_ri;
//              S_ji = sum_r [act_rj > 0] dx_ri, Sb_j = sum_r [act_rj > 0] dout_r (in row order)
//              g_w1[j][i] = w2_j S_ji, g_b1_j = w2_j Sb_j, g_w2_j = sum_r fma(act_rj, dout_r, .)
//              g_b2 = TreeSum16 of per-lane sums of dout_r (row r in lane r mod 16)
//   Adam       m = fma(b1, m, (1 - b1) g), v = fma(b2, v, (1 - b2) (g g)),
//              p = p - (lr_t m) / (sqrt(v) + eps)   (Keras form, adam.h)
// The portable backend therefore gives the AVX-512 backend's bits on a CPU with FMA. The
// project compiles with -ffp-contract=off (the CartPole core's bit-exactness): the kernel's
// FMAs are written out (intrinsics, std::fma), part of the definition above, never left to
// the compiler's choice of which a*b+c to fuse; one rounding instead of two is also closer to
// the float64 reference.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/adam.h"
#include "core/mlp.h"

namespace qscope {

constexpr int kFitLanes = 16;  // hidden units per SIMD block (the fp32 lanes of AVX-512)

enum class FitBackend {
  kPortable,  // plain loops (auto-vectorised), any input count
  kAvx512,    // AVX-512F intrinsics, 5 inputs; only when the build targets AVX-512F
};

// True when this build contains the AVX-512 backend.
bool HaveAvx512FitBackend();
// The fastest backend for nets with `inputs` inputs in this build.
FitBackend DefaultFitBackend(int inputs);

// 64-byte aligned float array, zero-filled on allocation.
class AlignedFloats {
 public:
  AlignedFloats() = default;
  explicit AlignedFloats(size_t n);
  float* data() { return data_.get(); }
  const float* data() const { return data_.get(); }
  size_t size() const { return size_; }

 private:
  struct Free {
    void operator()(float* p) const;
  };
  std::unique_ptr<float[], Free> data_;
  size_t size_ = 0;
};

// One net's fit state: packed parameters, gradient, Adam moments and the scratch of one batch
// (allocated once; steps never allocate).
class FitKernelNet {
 public:
  // Rows per chunk of a forward pass without gradient (validation).
  static constexpr int kForwardChunk = 256;
  // Floats per row of the backward pass's per-row record (inputs + 1 <= 16).
  static constexpr int kDxdStride = 16;

  // A zero net with `inputs` (1..15) inputs and `hidden` units, for batches of up to
  // `max_batch` rows, run on `backend` (kAvx512 needs HaveAvx512FitBackend() and inputs 5).
  FitKernelNet(int inputs, int hidden, int max_batch, FitBackend backend);

  int inputs() const { return inputs_; }
  int hidden() const { return hidden_; }
  int blocks() const { return blocks_; }                     // ceil(hidden / 16)
  int padded_hidden() const { return blocks_ * kFitLanes; }  // Hp
  int num_packed() const { return static_cast<int>(params_.size()); }
  FitBackend backend() const { return backend_; }

  // Packed layout: w1 (inputs x Hp, input-major: w1[i * Hp + j]) | b1 (Hp) | w2 (Hp) |
  // b2 (lane 0 of one more block of 16). Padding units and lanes are zero.
  const float* params() const { return params_.data(); }
  float* params() { return params_.data(); }
  const float* grad() const { return grad_.data(); }
  float* mutable_grad() { return grad_.data(); }  // AdamStep uses it as given (tests set it)
  // Packed index of the Mlp flat parameter index q (Mlp::params() layout).
  int PackedIndex(int q) const;

  // Copies a net in (same inputs and hidden) and clears the Adam state.
  void SetNet(const Mlp& net);
  // Copies the packed parameters out into `net` (resized to inputs x hidden).
  void GetNet(Mlp* net) const;
  void ResetAdam();
  int64_t adam_steps() const { return adam_steps_; }

  // Input rows are columns of a column-major matrix x (`inputs` floats per column, as
  // Eigen::MatrixXf), picked by column indices: no copies of the rows.
  // Outputs of the net for the columns cols[0..n) (any n >= 0), in chunks of kForwardChunk.
  void Forward(const float* x, const int* cols, int n, float* out);
  // Gradient of the mean squared error of the batch cols[0..m) (m in 1..max_batch) with
  // targets y[0..m) into grad(); returns the sum of the squared errors.
  double Gradient(const float* x, const int* cols, const float* y, int m);
  // One Adam update of params() with grad().
  void AdamStep(const AdamOptions& options);
  // Gradient then Adam; returns the batch's sum of squared errors before the update.
  double Step(const float* x, const int* cols, const float* y, int m, const AdamOptions& options);

  // Raw state for the backends.
  struct View {
    int inputs, blocks;
    float* params;
    float* grad;
    float* adam_m;
    float* adam_v;
    int num_packed;
    float* act;       // max_batch x Hp: activations of the batch
    float* lane_out;  // rows x 16 (rows: max(kForwardChunk, max_batch rounded up to 16)):
                      // per-lane output sums before TreeSum16
    float* dxd;       // max_batch x kDxdStride: dout x_i for i < inputs, then dout (the
                      // AVX-512 backend packs rows kXRowStride apart)
    float* xrows;     // rows x kXRowStride (rows as lane_out): a batch's input rows packed
                      // in order, zero past the inputs (the AVX-512 backend's copy)
  };
  // Floats per packed input row of View::xrows.
  static constexpr int kXRowStride = 8;

 private:
  View MakeView();
  int inputs_, hidden_, blocks_, max_batch_;
  FitBackend backend_;
  AlignedFloats params_, grad_, adam_m_, adam_v_, act_, lane_out_, dxd_, xrows_;
  int64_t adam_steps_ = 0;
  double beta1_power_ = 1, beta2_power_ = 1;
};

// Per-step constants of Adam in float32 (lr_t from the step count, computed in double).
struct AdamStepConstants {
  float lr_t, beta1, one_minus_beta1, beta2, one_minus_beta2, epsilon;
};

// The backends: the same three operations on a View (see the arithmetic at the top).
namespace fit_portable {
void Forward(const FitKernelNet::View& v, const float* x, const int* cols, int n, float* out);
double Gradient(const FitKernelNet::View& v, const float* x, const int* cols, const float* y,
                int m);
void Adam(const FitKernelNet::View& v, const AdamStepConstants& c);
}  // namespace fit_portable
namespace fit_avx512 {
void Forward(const FitKernelNet::View& v, const float* x, const int* cols, int n, float* out);
double Gradient(const FitKernelNet::View& v, const float* x, const int* cols, const float* y,
                int m);
void Adam(const FitKernelNet::View& v, const AdamStepConstants& c);
}  // namespace fit_avx512

}  // namespace qscope
