#include "core/lockstep_kernel.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace qscope {
namespace {

int RoundUp(int n, int to) { return (n + to - 1) / to * to; }

}  // namespace

FitBackend DefaultFitBackend(int inputs) {
  return HaveAvx512FitBackend() && inputs == 5 ? FitBackend::kAvx512 : FitBackend::kPortable;
}

AlignedFloats::AlignedFloats(size_t n) : size_(n) {
  const size_t bytes = std::max<size_t>(64, RoundUp(static_cast<int>(n * sizeof(float)), 64));
  void* p = std::aligned_alloc(64, bytes);
  if (!p) throw std::bad_alloc();
  data_.reset(static_cast<float*>(p));
  std::fill_n(data_.get(), bytes / sizeof(float), 0.0f);
}

void AlignedFloats::Free::operator()(float* p) const { std::free(p); }

FitKernelNet::FitKernelNet(int inputs, int hidden, int max_batch, FitBackend backend)
    : inputs_(inputs),
      hidden_(hidden),
      blocks_((hidden + kFitLanes - 1) / kFitLanes),
      max_batch_(max_batch),
      backend_(backend) {
  if (inputs < 1 || inputs > 15 || hidden < 1 || max_batch < 1) {
    throw std::invalid_argument("FitKernelNet: need 1..15 inputs, hidden >= 1, max_batch >= 1");
  }
  if (backend == FitBackend::kAvx512 && (!HaveAvx512FitBackend() || inputs != 5)) {
    throw std::invalid_argument(
        "FitKernelNet: the AVX-512 backend needs an AVX-512F build and 5 inputs");
  }
  const size_t hp = padded_hidden();
  const size_t packed = (inputs + 2) * hp + kFitLanes;
  params_ = AlignedFloats(packed);
  grad_ = AlignedFloats(packed);
  adam_m_ = AlignedFloats(packed);
  adam_v_ = AlignedFloats(packed);
  act_ = AlignedFloats(static_cast<size_t>(max_batch) * hp);
  const int lane_rows = std::max(kForwardChunk, RoundUp(max_batch, kFitLanes));
  lane_out_ = AlignedFloats(static_cast<size_t>(lane_rows) * kFitLanes);
  dxd_ = AlignedFloats(static_cast<size_t>(max_batch) * kDxdStride);
  xrows_ = AlignedFloats(static_cast<size_t>(lane_rows) * kXRowStride);
}

int FitKernelNet::PackedIndex(int q) const {
  const int h = hidden_, hp = padded_hidden();
  if (q < h * inputs_) return (q / h) * hp + q % h;  // w1 column-major (h x inputs)
  q -= h * inputs_;
  if (q < h) return inputs_ * hp + q;  // b1
  q -= h;
  if (q < h) return (inputs_ + 1) * hp + q;  // w2
  return (inputs_ + 2) * hp;                 // b2
}

void FitKernelNet::SetNet(const Mlp& net) {
  if (net.inputs() != inputs_ || net.hidden() != hidden_) {
    throw std::invalid_argument("FitKernelNet::SetNet: net shape differs from the kernel's");
  }
  std::fill_n(params_.data(), params_.size(), 0.0f);
  const float* p = net.params().data();
  for (int q = 0; q < net.NumParameters(); ++q) params_.data()[PackedIndex(q)] = p[q];
  ResetAdam();
}

void FitKernelNet::GetNet(Mlp* net) const {
  if (net->inputs() != inputs_ || net->hidden() != hidden_) *net = Mlp(inputs_, hidden_);
  float* p = net->params().data();
  for (int q = 0; q < net->NumParameters(); ++q) p[q] = params_.data()[PackedIndex(q)];
}

void FitKernelNet::ResetAdam() {
  std::fill_n(adam_m_.data(), adam_m_.size(), 0.0f);
  std::fill_n(adam_v_.data(), adam_v_.size(), 0.0f);
  adam_steps_ = 0;
  beta1_power_ = beta2_power_ = 1;
}

FitKernelNet::View FitKernelNet::MakeView() {
  return {inputs_,      blocks_,     params_.data(),   grad_.data(), adam_m_.data(), adam_v_.data(),
          num_packed(), act_.data(), lane_out_.data(), dxd_.data(),  xrows_.data()};
}

void FitKernelNet::Forward(const float* x, const int* cols, int n, float* out) {
  if (n <= 0) return;
  const View v = MakeView();
  if (backend_ == FitBackend::kAvx512) {
    fit_avx512::Forward(v, x, cols, n, out);
  } else {
    fit_portable::Forward(v, x, cols, n, out);
  }
}

double FitKernelNet::Gradient(const float* x, const int* cols, const float* y, int m) {
  if (m < 1 || m > max_batch_)
    throw std::invalid_argument("FitKernelNet::Gradient: bad batch size");
  const View v = MakeView();
  return backend_ == FitBackend::kAvx512 ? fit_avx512::Gradient(v, x, cols, y, m)
                                         : fit_portable::Gradient(v, x, cols, y, m);
}

void FitKernelNet::AdamStep(const AdamOptions& o) {
  ++adam_steps_;
  beta1_power_ *= o.beta1;
  beta2_power_ *= o.beta2;
  const float b1 = static_cast<float>(o.beta1), b2 = static_cast<float>(o.beta2);
  const AdamStepConstants c{
      static_cast<float>(o.learning_rate * std::sqrt(1 - beta2_power_) / (1 - beta1_power_)),
      b1,
      1.0f - b1,
      b2,
      1.0f - b2,
      static_cast<float>(o.epsilon)};
  const View v = MakeView();
  if (backend_ == FitBackend::kAvx512) {
    fit_avx512::Adam(v, c);
  } else {
    fit_portable::Adam(v, c);
  }
}

double FitKernelNet::Step(const float* x, const int* cols, const float* y, int m,
                          const AdamOptions& options) {
  const double loss = Gradient(x, cols, y, m);
  AdamStep(options);
  return loss;
}

}  // namespace qscope
