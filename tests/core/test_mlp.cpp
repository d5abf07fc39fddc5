// Mlp: gradients against central finite differences of a double-precision naive loss, Glorot
// initialisation, and the fast Q-kernel against the plain forward pass for a trained net.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "core/mlp.h"
#include "core/qnet_kernel.h"
#include "core/rng.h"
#include "core/train.h"

using qscope::Mlp;

namespace {

// Reference loss in double, written as the textbook loop (not the Eigen code under test).
double NaiveLoss(const std::vector<double>& p, int in, int h, const Eigen::MatrixXf& x,
                 const Eigen::RowVectorXf& y) {
  double loss = 0;
  for (int k = 0; k < x.cols(); ++k) {
    double out = p[h * (in + 2)];
    for (int j = 0; j < h; ++j) {
      double pre = p[h * in + j];
      for (int i = 0; i < in; ++i) pre += p[j + i * h] * x(i, k);  // column-major w1
      out += p[h * (in + 1) + j] * std::max(pre, 0.0);
    }
    loss += (out - y[k]) * (out - y[k]);
  }
  return loss / x.cols();
}

Eigen::MatrixXf RandomInputs(int rows, int cols, uint64_t seed) {
  qscope::Rng rng(seed);
  Eigen::MatrixXf x(rows, cols);
  for (int k = 0; k < cols; ++k) {
    for (int i = 0; i < rows; ++i) x(i, k) = static_cast<float>(rng.Uniform(-1, 1));
  }
  return x;
}

}  // namespace

TEST_CASE("mlp gradient matches central finite differences", "[core][mlp]") {
  const int in = 5, h = 7, n = 13;
  Mlp net(in, h);
  net.InitGlorotUniform(42);
  qscope::Rng rng(7);
  for (int j = 0; j < h; ++j) net.b1()[j] = static_cast<float>(rng.Uniform(-0.3, 0.3));
  net.b2() = 0.2f;
  const Eigen::MatrixXf x = RandomInputs(in, n, 3);
  Eigen::RowVectorXf y(n);
  for (int k = 0; k < n; ++k) y[k] = static_cast<float>(rng.Uniform(-1, 1));
  Eigen::VectorXf grad;
  qscope::MlpWorkspace work;
  const float loss = qscope::MseLossAndGradient(net, x, y, &grad, &work);
  std::vector<double> p(net.params().data(), net.params().data() + net.NumParameters());
  CHECK(loss == Approx(NaiveLoss(p, in, h, x, y)).epsilon(1e-5));
  const double step = 1e-4;
  double max_err = 0, max_g = 0;
  for (int q = 0; q < net.NumParameters(); ++q) {
    std::vector<double> plus = p, minus = p;
    plus[q] += step;
    minus[q] -= step;
    const double fd = (NaiveLoss(plus, in, h, x, y) - NaiveLoss(minus, in, h, x, y)) / (2 * step);
    max_err = std::max(max_err, std::abs(fd - grad[q]));
    max_g = std::max(max_g, std::abs(fd));
  }
  INFO("max |fd - analytic| = " << max_err << ", max |fd| = " << max_g);
  CHECK(max_g > 0.01);
  CHECK(max_err <= 1e-4 * std::max(1.0, max_g));
}

TEST_CASE("mlp forward matches the naive loop", "[core][mlp]") {
  Mlp net(5, 64);
  net.InitGlorotUniform(5);
  const Eigen::MatrixXf x = RandomInputs(5, 2500, 9);  // more than one 1024-column chunk
  Eigen::VectorXf out;
  net.Forward(x, &out);
  std::vector<double> p(net.params().data(), net.params().data() + net.NumParameters());
  for (int k : {0, 1, 1023, 1024, 2499}) {
    double ref = p[64 * 7];
    for (int j = 0; j < 64; ++j) {
      double pre = p[64 * 5 + j];
      for (int i = 0; i < 5; ++i) pre += p[j + i * 64] * x(i, k);
      ref += p[64 * 6 + j] * std::max(pre, 0.0);
    }
    CHECK(out[k] == Approx(ref).margin(1e-5));
  }
}

TEST_CASE("glorot-uniform init: bounds, zero biases, same seed same bits", "[core][mlp]") {
  Mlp a(5, 64), b(5, 64), c(5, 64);
  a.InitGlorotUniform(11);
  b.InitGlorotUniform(11);
  c.InitGlorotUniform(12);
  CHECK(a.params() == b.params());
  CHECK(a.params() != c.params());
  const double limit1 = std::sqrt(6.0 / 69), limit2 = std::sqrt(6.0 / 65);
  CHECK(a.w1().cwiseAbs().maxCoeff() <= limit1);
  CHECK(a.w2().cwiseAbs().maxCoeff() <= limit2);
  CHECK(a.b1().isZero(0));
  CHECK(a.b2() == 0.0f);
  // U(-l, l) has variance l^2 / 3: 320 draws put the sample variance well within 25%
  const double var1 = a.w1().squaredNorm() / 320.0;
  CHECK(var1 == Approx(limit1 * limit1 / 3).epsilon(0.25));
  CHECK(a.w1().cwiseAbs().maxCoeff() > 0.8 * limit1);
}

TEST_CASE("fast Q-kernel agrees with the plain forward pass of an exported trained net",
          "[core][mlp]") {
  // a quick fit of a function with an action-dependent sign so the two actions differ
  const int n = 1500;
  Eigen::MatrixXf x = RandomInputs(5, n, 21);
  Eigen::RowVectorXf y(n);
  for (int k = 0; k < n; ++k) {
    x(4, k) = k % 2;
    y[k] = std::sin(2 * x(2, k)) * (x(4, k) > 0.5f ? 1.0f : -1.0f) + 0.3f * x(0, k);
  }
  qscope::FitOptions fo;
  fo.max_epochs = 40;
  fo.seed = 3;
  const qscope::FitResult fit = qscope::FitMlp(x, y, fo);
  const qscope::QNetWeights q = fit.net.ToQNetWeights();
  REQUIRE(q.IsConsistent());
  CHECK(Mlp::FromQNetWeights(q).params() == fit.net.params());  // export is lossless

  const int m = 301;  // not a multiple of the kernel's tile
  const Eigen::MatrixXf s = RandomInputs(4, m, 33);
  std::vector<float> sx(m), sxd(m), st(m), std_(m), q0(m), q1(m);
  for (int k = 0; k < m; ++k) {
    sx[k] = s(0, k);
    sxd[k] = s(1, k);
    st[k] = s(2, k);
    std_[k] = s(3, k);
  }
  qscope::EvaluateQBothActions(q, m, sx.data(), sxd.data(), st.data(), std_.data(), q0.data(),
                               q1.data());
  std::vector<uint8_t> actions(m);
  qscope::GreedyActions(q, m, sx.data(), sxd.data(), st.data(), std_.data(), actions.data());
  Eigen::MatrixXf in(5, 2 * m);
  int clear = 0;
  for (int k = 0; k < m; ++k) {
    const float left[5] = {sx[k], sxd[k], st[k], std_[k], 0.0f};
    const float right[5] = {sx[k], sxd[k], st[k], std_[k], 1.0f};
    const float p0 = qscope::EvaluateQPlain(q, left), p1 = qscope::EvaluateQPlain(q, right);
    CHECK(q0[k] == Approx(p0).margin(1e-5));
    CHECK(q1[k] == Approx(p1).margin(1e-5));
    if (std::abs(p1 - p0) > 1e-4) {
      ++clear;
      CHECK(actions[k] == (p1 > p0 ? 1 : 0));
    }
    for (int i = 0; i < 4; ++i) in(i, 2 * k) = in(i, 2 * k + 1) = s(i, k);
    in(4, 2 * k) = 0;
    in(4, 2 * k + 1) = 1;
  }
  CHECK(clear > m / 2);
  Eigen::VectorXf out;
  fit.net.Forward(in, &out);
  for (int k = 0; k < m; ++k) {
    CHECK(out[2 * k] == Approx(q0[k]).margin(1e-5));
    CHECK(out[2 * k + 1] == Approx(q1[k]).margin(1e-5));
  }
}
