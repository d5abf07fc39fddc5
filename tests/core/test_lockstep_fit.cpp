// The lockstep fitter and its kernel against references it does not share code with: a naive
// float64 loop of the same algorithm (same split, shuffles and init; textbook gradient, Adam in
// double), central finite differences, hand-computed Adam steps; the two backends against each
// other bit for bit; and independence of N, of a net's position and of the thread count.
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <mutex>
#include <numeric>
#include <vector>

#include "core/lockstep_fit.h"
#include "core/lockstep_kernel.h"
#include "core/rng.h"
#include "core/train.h"

using namespace qscope;

namespace {

// y = sin(2 x0) + 0.5 x1^2 - x2 x3 + 0.3 a on U(-1, 1)^4 x {0, 1} (as test_train.cpp).
void SmoothProblem(int n, uint64_t seed, Eigen::MatrixXf* x, std::vector<float>* y) {
  Rng rng(seed);
  x->resize(5, n);
  y->resize(n);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i) (*x)(i, k) = static_cast<float>(rng.Uniform(-1, 1));
    (*x)(4, k) = static_cast<float>(rng.Bit());
    const auto c = x->col(k);
    (*y)[k] = std::sin(2 * c[0]) + 0.5f * c[1] * c[1] - c[2] * c[3] + 0.3f * c[4];
  }
}

// ---- the naive float64 reference: textbook loops, nothing shared with the kernel ----------

struct Net64 {
  int in, h;
  std::vector<double> p;  // Mlp flat layout: w1 (h x in, column-major) | b1 | w2 | b2
  explicit Net64(const Mlp& net)
      : in(net.inputs()),
        h(net.hidden()),
        p(net.params().data(), net.params().data() + net.NumParameters()) {}
  double& w1(int j, int i) { return p[i * h + j]; }
  double w1(int j, int i) const { return p[i * h + j]; }
  double b1(int j) const { return p[h * in + j]; }
  double w2(int j) const { return p[h * (in + 1) + j]; }
  double b2() const { return p[h * (in + 2)]; }
  double Forward(const Eigen::MatrixXf& x, int c, std::vector<double>* act = nullptr) const {
    double out = b2();
    for (int j = 0; j < h; ++j) {
      double pre = b1(j);
      for (int i = 0; i < in; ++i) pre += w1(j, i) * x(i, c);
      const double a = pre > 0 ? pre : 0;
      if (act) (*act)[j] = a;
      out += w2(j) * a;
    }
    return out;
  }
};

// Mean squared error of the batch and its gradient (textbook backpropagation).
double Gradient64(const Net64& net, const Eigen::MatrixXf& x, const std::vector<int>& cols,
                  const std::vector<float>& y, std::vector<double>* g) {
  const int h = net.h, in = net.in, m = static_cast<int>(cols.size());
  g->assign(net.p.size(), 0.0);
  std::vector<double> act(h);
  double loss = 0;
  for (int r = 0; r < m; ++r) {
    const double d = net.Forward(x, cols[r], &act) - y[r];
    loss += d * d;
    const double dout = 2 * d / m;
    for (int j = 0; j < h; ++j) {
      (*g)[h * (in + 1) + j] += act[j] * dout;
      if (act[j] > 0) {
        const double dh = net.w2(j) * dout;
        for (int i = 0; i < in; ++i) (*g)[i * h + j] += dh * x(i, cols[r]);
        (*g)[h * in + j] += dh;
      }
    }
    (*g)[h * (in + 2)] += dout;
  }
  return loss / m;
}

// Adam of adam.h in double. As in Keras (and the kernel), the decay rates of the moments are
// the float32 values of beta1, beta2 and epsilon: 1 - 0.999f is 1.0000467e-3, not 1e-3, a
// difference of 5e-5 relative in v that is part of the algorithm, not rounding noise.
struct Adam64 {
  AdamOptions o;
  std::vector<double> m, v;
  int t = 0;
  void Step(std::vector<double>* p, const std::vector<double>& g) {
    if (m.empty()) m.assign(p->size(), 0.0), v.assign(p->size(), 0.0);
    ++t;
    const double lr_t =
        o.learning_rate * std::sqrt(1 - std::pow(o.beta2, t)) / (1 - std::pow(o.beta1, t));
    const double b1 = static_cast<float>(o.beta1), b2 = static_cast<float>(o.beta2);
    const double eps = static_cast<float>(o.epsilon);
    for (size_t k = 0; k < p->size(); ++k) {
      m[k] = b1 * m[k] + (1 - b1) * g[k];
      v[k] = b2 * v[k] + (1 - b2) * g[k] * g[k];
      (*p)[k] -= lr_t * m[k] / (std::sqrt(v[k]) + eps);
    }
  }
};

struct Fit64 {
  Net64 net;
  std::vector<double> train_curve, val_curve;
};

// The fit of train.h for `epochs` epochs (no early stopping), all in double: the split,
// init and shuffles from the same seeds as the fitter, re-derived here.
Fit64 NaiveFit64(const Eigen::MatrixXf& x, const std::vector<float>& y, const FitOptions& fo,
                 int epochs) {
  Mlp init(5, fo.hidden);
  init.InitGlorotUniform(DeriveSeed(fo.seed, {0}));
  Fit64 f{Net64(init), {}, {}};
  std::vector<int> tr, va;
  SplitRows(static_cast<int>(y.size()), fo.validation_fraction, DeriveSeed(fo.seed, {1}), &tr, &va);
  Rng rng(DeriveSeed(fo.seed, {2}));
  std::vector<int> order(tr.size());
  std::iota(order.begin(), order.end(), 0);
  Adam64 adam{fo.adam, {}, {}, 0};
  std::vector<double> g;
  for (int e = 0; e < epochs; ++e) {
    for (size_t i = order.size(); i > 1; --i) {  // Fisher-Yates from the back
      std::swap(order[i - 1], order[rng.Below(static_cast<uint32_t>(i))]);
    }
    double sum = 0;
    for (size_t s = 0; s < order.size(); s += fo.batch_size) {
      std::vector<int> cols;
      std::vector<float> yb;
      for (size_t k = s; k < std::min(order.size(), s + fo.batch_size); ++k) {
        cols.push_back(tr[order[k]]);
        yb.push_back(y[tr[order[k]]]);
      }
      sum += Gradient64(f.net, x, cols, yb, &g) * static_cast<double>(cols.size());
      adam.Step(&f.net.p, g);
    }
    f.train_curve.push_back(sum / static_cast<double>(tr.size()));
    double val = 0;
    for (int c : va) val += std::pow(f.net.Forward(x, c) - y[c], 2);
    f.val_curve.push_back(val / static_cast<double>(va.size()));
  }
  return f;
}

std::vector<double> Params(const Mlp& net) {
  return {net.params().data(), net.params().data() + net.NumParameters()};
}

double MaxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

std::vector<FitBackend> Backends() {
  std::vector<FitBackend> b{FitBackend::kPortable};
  if (HaveAvx512FitBackend()) b.push_back(FitBackend::kAvx512);
  return b;
}

const char* Name(FitBackend b) { return b == FitBackend::kAvx512 ? "avx512" : "portable"; }

Mlp RandomNet(int in, int h, uint64_t seed) {
  Mlp net(in, h);
  net.InitGlorotUniform(seed);
  Rng rng(seed + 1);
  for (int j = 0; j < h; ++j) net.b1()[j] = static_cast<float>(rng.Uniform(-0.3, 0.3));
  net.b2() = 0.2f;
  return net;
}

bool SameResult(const FitResult& a, const FitResult& b) {
  return a.net.params() == b.net.params() && a.train_curve == b.train_curve &&
         a.val_curve == b.val_curve && a.epochs == b.epochs && a.best_epoch == b.best_epoch &&
         a.best_val == b.best_val && a.hit_cap == b.hit_cap;
}

}  // namespace

TEST_CASE("kernel gradient matches central finite differences of the float64 loss",
          "[core][lockstep]") {
  // h = 7 and 21 leave padding units in the last 16-lane block; 64 fills four blocks
  for (FitBackend backend : Backends()) {
    for (int h : {7, 21, 64}) {
      const int in = 5, n = 37;
      const Mlp net = RandomNet(in, h, 40 + h);
      Eigen::MatrixXf x = Eigen::MatrixXf::Random(in, 50);
      std::vector<int> cols(n);
      std::vector<float> y(n);
      Rng rng(9);
      for (int r = 0; r < n; ++r) {
        cols[r] = static_cast<int>(rng.Below(50));  // repeats allowed
        y[r] = static_cast<float>(rng.Uniform(-1, 1));
      }
      FitKernelNet k(in, h, 64, backend);
      k.SetNet(net);
      const double sse = k.Gradient(x.data(), cols.data(), y.data(), n);
      Net64 ref(net);
      std::vector<double> g64;
      const double loss64 = Gradient64(ref, x, cols, y, &g64);
      CHECK(sse / n == Approx(loss64).epsilon(1e-5));
      // the kernel against float64 backpropagation (exact derivatives in double): float32 sums
      // of 37 products carry a relative error of a few 1e-7 of the largest term
      double max_err = 0, max_g = 0, max_fd_err = 0;
      for (size_t q = 0; q < ref.p.size(); ++q) {
        max_err =
            std::max(max_err, std::abs(g64[q] - k.grad()[k.PackedIndex(static_cast<int>(q))]));
        max_g = std::max(max_g, std::abs(g64[q]));
      }
      // and the backpropagation against central differences of the float64 loss (step 1e-6:
      // truncation ~1e-12, rounding ~1e-10, and a ReLU kink inside the step is unlikely)
      const double step = 1e-6;
      for (size_t q = 0; q < ref.p.size(); ++q) {
        Net64 plus = ref, minus = ref;
        plus.p[q] += step;
        minus.p[q] -= step;
        std::vector<double> unused;
        const double fd =
            (Gradient64(plus, x, cols, y, &unused) - Gradient64(minus, x, cols, y, &unused)) /
            (2 * step);
        max_fd_err = std::max(max_fd_err, std::abs(fd - g64[q]));
      }
      INFO(Name(backend) << " h " << h << ": max |kernel - float64 backprop| " << max_err
                         << ", max |fd - float64 backprop| " << max_fd_err << ", max |g| "
                         << max_g);
      CHECK(max_g > 0.01);
      CHECK(max_err <= 1e-5 * max_g);
      CHECK(max_fd_err <= 1e-6 * max_g);
      // padding units and lanes get exactly zero gradient, so they never move
      for (int p = 0; p < k.num_packed(); ++p) {
        bool real = false;
        for (size_t q = 0; q < ref.p.size() && !real; ++q)
          real = k.PackedIndex(static_cast<int>(q)) == p;
        if (!real) CHECK(k.grad()[p] == 0.0f);
      }
    }
  }
}

TEST_CASE("kernel: packing is lossless and padding stays zero through Adam steps",
          "[core][lockstep]") {
  for (FitBackend backend : Backends()) {
    const Mlp net = RandomNet(5, 40, 3);  // Hp = 48
    FitKernelNet k(5, 40, 100, backend);
    k.SetNet(net);
    Mlp back;
    k.GetNet(&back);
    CHECK(back.params() == net.params());
    Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 300);
    std::vector<int> cols(100);
    std::vector<float> y(100);
    std::iota(cols.begin(), cols.end(), 0);
    for (int r = 0; r < 100; ++r) y[r] = x(0, r) * x(1, r);
    for (int s = 0; s < 20; ++s) k.Step(x.data(), cols.data(), y.data(), 100, AdamOptions{});
    k.GetNet(&back);
    CHECK(back.params() != net.params());
    int nonzero_padding = 0;
    for (int p = 0; p < k.num_packed(); ++p) {
      bool real = false;
      for (int q = 0; q < net.NumParameters() && !real; ++q) real = k.PackedIndex(q) == p;
      if (!real && k.params()[p] != 0.0f) ++nonzero_padding;
    }
    CHECK(nonzero_padding == 0);
    CHECK(k.adam_steps() == 20);
  }
}

TEST_CASE("kernel Adam matches hand-computed Keras-form steps", "[core][lockstep]") {
  // the reference values of test_train.cpp's Adam test (float64 evaluation of adam.h's rule)
  const float grads[3][3] = {{0.3f, -2.0f, 1e-7f}, {-0.1f, 0.5f, -2e-7f}, {0.2f, 0.0f, 5e-8f}};
  const double expected[3][3] = {
      {0.49000010540814426, -0.9900000158113633, -0.00030653430031715517},
      {0.48599795972807863, -0.9853053413039776, -6.477888243950868e-05},
      {0.4799671458179456, -0.9816763443059248, 2.7522277945654636e-05}};
  for (FitBackend backend : Backends()) {
    FitKernelNet k(5, 16, 1, backend);
    k.params()[0] = 0.5f;
    k.params()[1] = -1.0f;
    k.params()[2] = 0.0f;
    for (int t = 0; t < 3; ++t) {
      for (int q = 0; q < 3; ++q) k.mutable_grad()[q] = grads[t][q];
      k.AdamStep(AdamOptions{});
      CHECK(k.params()[0] == Approx(expected[t][0]).margin(2e-7));
      CHECK(k.params()[1] == Approx(expected[t][1]).margin(2e-7));
      CHECK(k.params()[2] == Approx(expected[t][2]).epsilon(1e-4).margin(1e-9));
    }
  }
}

TEST_CASE("kernel against the naive float64 loop: one step, three epochs, a short fit",
          "[core][lockstep]") {
  Eigen::MatrixXf x;
  std::vector<float> y;
  SmoothProblem(1000, 11, &x, &y);
  FitOptions fo;
  fo.seed = 5;
  fo.patience = 1000;
  // one Adam step from the same init on the same first batch: Adam's first update is
  // lr g / (|g| + eps / sqrt(1 - beta2)), +-0.01 for all but near-zero gradients, so the
  // float32 gradient's ~1e-6 relative error barely reaches it; what is left is the rounding
  // of the parameters to float32 (|p| < 1: half an ulp <= 6e-8) and of the update
  for (FitBackend backend : Backends()) {
    Mlp init(5, 64);
    init.InitGlorotUniform(DeriveSeed(fo.seed, {0}));
    FitKernelNet k(5, 64, 100, backend);
    k.SetNet(init);
    std::vector<int> cols(100);
    std::vector<float> yb(100);
    for (int r = 0; r < 100; ++r) {
      cols[r] = 7 * r;
      yb[r] = y[cols[r]];
    }
    k.Gradient(x.data(), cols.data(), yb.data(), 100);
    Net64 ref(init);
    std::vector<double> g;
    Gradient64(ref, x, cols, yb, &g);
    std::vector<double> dg(g.size());
    double max_g = 0, max_dg = 0;
    for (size_t q = 0; q < g.size(); ++q) {
      dg[q] = std::abs(k.grad()[k.PackedIndex(static_cast<int>(q))] - g[q]);
      max_g = std::max(max_g, std::abs(g[q]));
      max_dg = std::max(max_dg, dg[q]);
    }
    k.AdamStep(fo.adam);
    Mlp after;
    k.GetNet(&after);
    Adam64 adam{fo.adam, {}, {}, 0};
    adam.Step(&ref.p, g);
    // the first update u(g) = lr sqrt(1 - beta2) g / (sqrt(1 - beta2) |g| + eps) has slope at
    // most lr sqrt(1 - beta2) / eps = 3162 (at g = 0): the gradient's error moves a parameter
    // by up to 3162 |dg|, plus the float32 rounding of p and of the update (~1 ulp)
    const double slope = fo.adam.learning_rate * std::sqrt(1 - fo.adam.beta2) / fo.adam.epsilon;
    double worst = 0;
    for (size_t q = 0; q < g.size(); ++q) {
      const double bound = slope * dg[q] + 0x1.0p-23 * (std::abs(ref.p[q]) + 0.01);
      worst = std::max(worst, std::abs(after.params()[q] - ref.p[q]) / bound);
    }
    INFO(Name(backend) << ": gradient max |kernel - float64| " << max_dg << " of max |g| " << max_g
                       << "; worst parameter error / bound " << worst);
    CHECK(max_dg <= 1e-5 * max_g);
    CHECK(worst <= 1.0);
  }
  // three epochs (21 steps of 100 of the 700 training rows) and a 40-epoch fit (280 steps).
  // Each step rounds every parameter
  // to float32 (half an ulp, 2^-24 relative, for |p| ~ 1); with no amplification by the
  // dynamics those errors add up at worst linearly, T 2^-24 after T steps (1.3e-6 and 1.7e-5).
  // That bound holds for parameters and, relative, for the curves; measured on this problem:
  // 1e-7 and 4e-7 (parameters), 4e-8 and 3.5e-7 (curves), so the dynamics do not amplify here
  for (FitBackend backend : Backends()) {
    for (int epochs : {3, 40}) {
      fo.max_epochs = epochs;
      const FitJob job{y, {}, fo, nullptr};
      const FitResult r = FitMlpsOnBackend(x, std::span<const FitJob>(&job, 1), 1, backend)[0];
      REQUIRE(r.epochs == epochs);
      const Fit64 ref = NaiveFit64(x, y, fo, epochs);
      double curve_rel = 0;
      for (int e = 0; e < epochs; ++e) {
        curve_rel = std::max(curve_rel, std::abs(r.train_curve[e] / ref.train_curve[e] - 1));
        curve_rel = std::max(curve_rel, std::abs(r.val_curve[e] / ref.val_curve[e] - 1));
      }
      // the kernel keeps the best epoch's net; compare against the reference's last epoch only
      // when the last epoch was the best
      INFO(Name(backend) << " " << epochs << " epochs: max relative curve difference " << curve_rel
                         << ", final val " << r.val_curve.back() << " vs " << ref.val_curve.back());
      const double bound = epochs * 7 * 0x1.0p-24;
      CHECK(curve_rel < bound);
      if (r.best_epoch == epochs) {
        const double err = MaxAbsDiff(Params(r.net), ref.net.p);
        INFO("max |param difference| " << err);
        CHECK(err < bound);
      }
    }
  }
}

TEST_CASE("backends agree bit for bit where the CPU has FMA", "[core][lockstep]") {
#ifndef FP_FAST_FMAF
  WARN("no fast FMA in this build: the portable backend rounds a*b+c twice, not compared");
  return;
#endif
  if (!HaveAvx512FitBackend()) {
    WARN("no AVX-512 backend in this build: nothing to compare");
    return;
  }
  Eigen::MatrixXf x;
  std::vector<float> y;
  SmoothProblem(900, 12, &x, &y);
  // 630 training rows: batches of 64 leave a last batch of 54, not a multiple of 16; batches
  // of 97 are odd (the AVX-512 backend builds dout x two rows at a time)
  for (int batch : {64, 97}) {
    for (int h : {64, 40, 16, 100}) {
      FitOptions fo;
      fo.hidden = h;
      fo.seed = 70 + h;
      fo.max_epochs = 12;
      fo.batch_size = batch;
      const FitJob job{y, {}, fo, nullptr};
      const FitResult a =
          FitMlpsOnBackend(x, std::span<const FitJob>(&job, 1), 1, FitBackend::kPortable)[0];
      const FitResult b =
          FitMlpsOnBackend(x, std::span<const FitJob>(&job, 1), 1, FitBackend::kAvx512)[0];
      INFO("hidden " << h << ", batch " << batch);
      CHECK(SameResult(a, b));
    }
  }
}

TEST_CASE("lockstep fit: a net's result depends on neither N, its position nor the threads",
          "[core][lockstep]") {
  Eigen::MatrixXf x;
  std::vector<float> y;
  SmoothProblem(800, 13, &x, &y);
  std::vector<float> y2(y.size());
  for (size_t k = 0; k < y.size(); ++k) y2[k] = 2 * y[k] - 1;
  std::vector<int> subset;
  for (int c = 0; c < 800; c += 3) subset.push_back(c);
  std::vector<float> y_subset;
  for (int c : subset) y_subset.push_back(y[c]);
  FitOptions fo;
  fo.max_epochs = 8;
  auto job = [&](uint64_t seed, int kind) {
    FitOptions o = fo;
    o.seed = seed;
    if (kind == 1) return FitJob{y2, {}, o, nullptr};
    if (kind == 2) return FitJob{y_subset, subset, o, nullptr};
    if (kind == 3) o.hidden = 24;
    return FitJob{y, {}, o, nullptr};
  };
  std::vector<FitJob> jobs;
  for (int k = 0; k < 7; ++k) jobs.push_back(job(100 + k, k % 4));
  const std::vector<FitResult> all = FitMlps(x, jobs, 1);
  const std::vector<FitResult> all2 = FitMlps(x, jobs, 2);
  const std::vector<FitResult> all3 = FitMlps(x, jobs, 3);
  for (size_t k = 0; k < jobs.size(); ++k) {
    INFO("job " << k);
    const FitResult alone = FitMlps(x, std::span<const FitJob>(&jobs[k], 1), 1)[0];
    CHECK(SameResult(alone, all[k]));
    CHECK(SameResult(alone, all2[k]));
    CHECK(SameResult(alone, all3[k]));
  }
  // another position among other jobs
  std::vector<FitJob> shuffled{jobs[5], jobs[0], jobs[3]};
  const std::vector<FitResult> other = FitMlps(x, shuffled, 2);
  CHECK(SameResult(other[0], all[5]));
  CHECK(SameResult(other[1], all[0]));
  CHECK(SameResult(other[2], all[3]));
  // different seeds and targets give different nets
  CHECK(all[0].net.params() != all[4].net.params());
  CHECK(all[0].net.params() != all[1].net.params());
  CHECK(all[3].net.hidden() == 24);
  // FitMlp is the N = 1 case
  Eigen::RowVectorXf yrow = Eigen::Map<const Eigen::RowVectorXf>(y.data(), y.size());
  CHECK(SameResult(FitMlp(x, yrow, jobs[0].options), all[0]));
}

TEST_CASE("lockstep fit: a row subset is the fit of those columns", "[core][lockstep]") {
  Eigen::MatrixXf x;
  std::vector<float> y;
  SmoothProblem(700, 14, &x, &y);
  std::vector<int> rows;
  for (int c = 699; c >= 0; c -= 2) rows.push_back(c);  // reversed, every other column
  rows.push_back(5);                                    // and a repeat
  Eigen::MatrixXf xs(5, rows.size());
  std::vector<float> ys(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    xs.col(k) = x.col(rows[k]);
    ys[k] = y[rows[k]];
  }
  FitOptions fo;
  fo.max_epochs = 6;
  fo.seed = 9;
  const FitJob on_subset{ys, rows, fo, nullptr}, on_copy{ys, {}, fo, nullptr};
  const FitResult a = FitMlps(x, std::span<const FitJob>(&on_subset, 1), 1)[0];
  const FitResult b = FitMlps(xs, std::span<const FitJob>(&on_copy, 1), 1)[0];
  CHECK(SameResult(a, b));
}

TEST_CASE("lockstep fit: progress, cancel, warm start and bad jobs", "[core][lockstep]") {
  Eigen::MatrixXf x;
  std::vector<float> y;
  SmoothProblem(400, 15, &x, &y);
  std::atomic<int64_t> epochs{0};
  std::atomic<bool> cancel{false};
  FitOptions fo;
  fo.max_epochs = 5;
  fo.epochs_done = &epochs;
  std::vector<FitJob> jobs(3, FitJob{y, {}, fo, nullptr});
  jobs[1].options.seed = 1;
  std::mutex mutex;
  std::vector<int> done_calls(3, 0);
  std::vector<double> done_val(3, 0);
  const auto r = FitMlps(x, jobs, 2, [&](size_t k, const FitResult& fit) {
    std::lock_guard<std::mutex> lock(mutex);
    ++done_calls[k];
    done_val[k] = fit.best_val;
  });
  CHECK(epochs.load() == 15);
  for (int k = 0; k < 3; ++k) {
    CHECK(done_calls[k] == 1);  // once per job, with its final result
    CHECK(done_val[k] == r[k].best_val);
  }
  // warm start: the job starts from the given net, so its first validation error is that net's
  const FitJob warm{y, {}, fo, &r[0].net};
  const FitResult w = FitMlps(x, std::span<const FitJob>(&warm, 1), 1)[0];
  std::vector<int> tr, va;
  SplitRows(400, 0.3, DeriveSeed(fo.seed, {1}), &tr, &va);
  std::vector<float> yv;
  for (int c : va) yv.push_back(y[c]);
  CHECK(w.best_val <= FitKernelMse(r[0].net, x, va, yv));
  CHECK(r[0].best_val == FitKernelMse(r[0].net, x, va, yv));
  cancel = true;
  FitJob cancelled{y, {}, fo, nullptr};
  cancelled.options.cancel = &cancel;
  const FitResult c = FitMlps(x, std::span<const FitJob>(&cancelled, 1), 1)[0];
  CHECK(c.cancelled);
  CHECK(c.epochs == 0);
  // bad input names the job
  std::vector<FitJob> bad = jobs;
  bad[2].targets = std::span<const float>(y.data(), 10);
  CHECK_THROWS_WITH(FitMlps(x, bad, 1), Catch::Contains("job 2") && Catch::Contains("length"));
  bad = jobs;
  const std::vector<int> outside{0, 1, 400};
  bad[1].rows = outside;
  bad[1].targets = std::span<const float>(y.data(), 3);
  CHECK_THROWS_WITH(FitMlps(x, bad, 1), Catch::Contains("job 1") && Catch::Contains("outside"));
  bad = jobs;
  bad[0].options.patience = 0;
  CHECK_THROWS_WITH(FitMlps(x, bad, 1), Catch::Contains("job 0"));
}
