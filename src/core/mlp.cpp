#include "core/mlp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.h"

namespace qscope {

Mlp::Mlp(int inputs, int hidden) : inputs_(inputs), hidden_(hidden) {
  if (inputs < 1 || hidden < 1) throw std::invalid_argument("Mlp: inputs and hidden must be >= 1");
  params_ = Eigen::VectorXf::Zero(hidden * (inputs + 2) + 1);
}

void Mlp::InitGlorotUniform(uint64_t seed) {
  Rng rng(seed);
  params_.setZero();
  const double limit1 = std::sqrt(6.0 / (inputs_ + hidden_));
  const double limit2 = std::sqrt(6.0 / (hidden_ + 1));
  auto w = w1();
  for (int j = 0; j < hidden_; ++j) {
    for (int i = 0; i < inputs_; ++i) w(j, i) = static_cast<float>(rng.Uniform(-limit1, limit1));
  }
  auto v = w2();
  for (int j = 0; j < hidden_; ++j) v[j] = static_cast<float>(rng.Uniform(-limit2, limit2));
}

void Mlp::Forward(const Eigen::Ref<const Eigen::MatrixXf>& x, Eigen::VectorXf* out) const {
  const Eigen::Index n = x.cols();
  out->resize(n);
  constexpr Eigen::Index kChunk = 1024;
  Eigen::MatrixXf pre(hidden_, std::min<Eigen::Index>(n, kChunk));
  for (Eigen::Index c = 0; c < n; c += kChunk) {
    const Eigen::Index m = std::min(kChunk, n - c);
    pre.resize(hidden_, m);
    pre.noalias() = w1() * x.middleCols(c, m);
    pre.colwise() += b1();
    out->segment(c, m).noalias() = pre.cwiseMax(0.0f).transpose() * w2();
    out->segment(c, m).array() += b2();
  }
}

QNetWeights Mlp::ToQNetWeights() const {
  if (inputs_ != QNetWeights::kInputs)
    throw std::invalid_argument("ToQNetWeights: net has != 5 inputs");
  QNetWeights q;
  q.hidden = hidden_;
  q.w1.resize(static_cast<size_t>(hidden_) * 5);
  q.b1.resize(hidden_);
  q.w2.resize(hidden_);
  const auto w = w1();
  for (int j = 0; j < hidden_; ++j) {
    for (int i = 0; i < 5; ++i) q.w1[j * 5 + i] = w(j, i);
    q.b1[j] = b1()[j];
    q.w2[j] = w2()[j];
  }
  q.b2 = b2();
  return q;
}

Mlp Mlp::FromQNetWeights(const QNetWeights& q) {
  if (!q.IsConsistent()) throw std::invalid_argument("FromQNetWeights: inconsistent weights");
  Mlp net(5, q.hidden);
  auto w = net.w1();
  for (int j = 0; j < q.hidden; ++j) {
    for (int i = 0; i < 5; ++i) w(j, i) = q.w1[j * 5 + i];
    net.b1()[j] = q.b1[j];
    net.w2()[j] = q.w2[j];
  }
  net.b2() = q.b2;
  return net;
}

float MseLossAndGradient(const Mlp& net, const Eigen::Ref<const Eigen::MatrixXf>& x,
                         const Eigen::Ref<const Eigen::RowVectorXf>& y, Eigen::VectorXf* grad,
                         MlpWorkspace* work) {
  const int h = net.hidden(), in = net.inputs();
  const Eigen::Index n = x.cols();
  MlpWorkspace& w = *work;
  w.pre.resize(h, n);
  w.act.resize(h, n);
  w.pre.noalias() = net.w1() * x;
  w.pre.colwise() += net.b1();
  w.act = w.pre.cwiseMax(0.0f);
  w.out.noalias() = net.w2().transpose() * w.act;
  w.out.array() += net.b2();
  w.dout = w.out - y;
  const float loss = w.dout.squaredNorm() / static_cast<float>(n);
  w.dout *= 2.0f / static_cast<float>(n);

  grad->resize(net.NumParameters());
  float* g = grad->data();
  Eigen::Map<Eigen::MatrixXf> g_w1(g, h, in);
  Eigen::Map<Eigen::VectorXf> g_b1(g + h * in, h);
  Eigen::Map<Eigen::VectorXf> g_w2(g + h * (in + 1), h);
  g_w2.noalias() = w.act * w.dout.transpose();
  g[h * (in + 2)] = w.dout.sum();
  // hidden gradient: w2 * dout masked by the ReLU's active set (pre > 0), reusing act
  w.act.noalias() = net.w2() * w.dout;
  w.act = (w.pre.array() > 0.0f).select(w.act, 0.0f);
  g_w1.noalias() = w.act * x.transpose();
  g_b1 = w.act.rowwise().sum();
  return loss;
}

double MseLoss(const Mlp& net, const Eigen::Ref<const Eigen::MatrixXf>& x,
               const Eigen::Ref<const Eigen::RowVectorXf>& y) {
  if (x.cols() == 0) return 0;
  Eigen::VectorXf out;
  net.Forward(x, &out);
  double sum = 0;
  for (Eigen::Index k = 0; k < x.cols(); ++k) {
    const double d = static_cast<double>(out[k]) - y[k];
    sum += d * d;
  }
  return sum / static_cast<double>(x.cols());
}

}  // namespace qscope
