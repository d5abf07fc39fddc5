// Targets of the three algorithms against naive per-row loops (plain forward pass, one
// CartPole step at a time), the learned model, and determinism over thread counts.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/cartpole.h"
#include "core/dataset.h"
#include "core/model.h"
#include "core/nfq.h"
#include "core/policy.h"
#include "core/reward.h"
#include "core/train.h"

using namespace qscope;

namespace {

// A fitted net on iteration-0 targets (rewards) of a small data set, shared by the tests.
struct Fixture {
  TransitionDataset data = CollectRandomDataset(1500, 12);
  QNetWeights q;
  Fixture() {
    const auto x = QNetInputs(data);
    Eigen::RowVectorXf y(data.size());
    for (size_t k = 0; k < data.size(); ++k) y[k] = static_cast<float>(data.reward[k]);
    FitOptions fo;
    fo.max_epochs = 30;
    fo.seed = 1;
    q = FitMlp(x, y, fo).net.ToQNetWeights();
  }
};

const Fixture& Shared() {
  static const Fixture f;
  return f;
}

float PlainQ(const QNetWeights& q, const CartPoleState& s, int a) {
  const Observation o = ToObservation(s);
  const float in[5] = {o.x, o.x_dot, o.theta, o.theta_dot, static_cast<float>(a)};
  return EvaluateQPlain(q, in);
}

}  // namespace

TEST_CASE("algorithm names parse", "[core][nfq]") {
  Algorithm a;
  REQUIRE(ParseAlgorithm("nfq", &a));
  CHECK(a == Algorithm::kNfq);
  REQUIRE(ParseAlgorithm("bsf-real", &a));
  CHECK(a == Algorithm::kBsfRealDyn);
  CHECK_FALSE(ParseAlgorithm("dqn", &a));
}

TEST_CASE("iteration 0 targets are the rewards", "[core][nfq]") {
  const auto& f = Shared();
  const auto t = ComputeTargets(f.data, nullptr, nullptr, {});
  CHECK(t == f.data.reward);
}

TEST_CASE("NFQ targets: r + gamma max_a Q(s', a), r alone at terminal s'", "[core][nfq]") {
  const auto& f = Shared();
  TargetOptions o;
  o.algorithm = Algorithm::kNfq;
  const auto t = ComputeTargets(f.data, &f.q, nullptr, o);
  int terminal = 0;
  for (size_t r = 0; r < f.data.size(); ++r) {
    if (f.data.terminated[r]) {
      ++terminal;
      CHECK(t[r] == f.data.reward[r]);
      continue;
    }
    const double best =
        std::max(PlainQ(f.q, f.data.next_state[r], 0), PlainQ(f.q, f.data.next_state[r], 1));
    CHECK(t[r] == Approx(f.data.reward[r] + 0.99 * best).margin(1e-5));
  }
  CHECK(terminal > 10);
}

TEST_CASE("BSF-real-dyn targets match a naive rollout loop", "[core][nfq]") {
  const auto& f = Shared();
  TargetOptions o;
  o.algorithm = Algorithm::kBsfRealDyn;
  o.horizon = 60;
  o.gamma = 0.95;
  const auto t = ComputeTargets(f.data, &f.q, nullptr, o);
  int compared = 0;
  for (size_t r = 0; r < f.data.size() && compared < 40; r += 37) {
    if (f.data.terminated[r]) {
      CHECK(t[r] == f.data.reward[r]);
      continue;
    }
    // naive: greedy w.r.t. the plain forward pass, one Step() at a time, reward.h's Reward
    CartPoleState s = f.data.next_state[r];
    double ret = 0, discount = 1;
    bool ambiguous = false;
    for (int k = 0; k < o.horizon; ++k) {
      const float q0 = PlainQ(f.q, s, 0), q1 = PlainQ(f.q, s, 1);
      if (std::abs(q1 - q0) < 1e-5) ambiguous = true;  // fast and plain kernels may round apart
      s = Step(s, q1 > q0 ? 1 : 0);
      ret += discount * Reward(s);
      discount *= o.gamma;
      if (IsTerminal(s)) break;
    }
    if (ambiguous) continue;
    ++compared;
    CHECK(t[r] == Approx(f.data.reward[r] + o.gamma * ret).margin(1e-9));
  }
  CHECK(compared >= 30);
}

TEST_CASE("learned transition model predicts CartPole steps and rolls out like a naive loop",
          "[core][nfq][model]") {
  const auto& f = Shared();
  FitOptions fo;
  fo.max_epochs = 60;
  std::vector<FitResult> fits;
  const TransitionModel m = FitTransitionModel(f.data, fo, 9, &fits);
  REQUIRE(m.IsConsistent());
  REQUIRE(fits.size() == 4);
  // one-step accuracy on fresh states: the error is small against the size of the change
  const auto test = CollectRandomDataset(300, 99);
  double err[4] = {0, 0, 0, 0}, size[4] = {0, 0, 0, 0};
  for (size_t r = 0; r < test.size(); ++r) {
    const CartPoleState p = PredictNextState(m, test.state[r], test.action[r]);
    const double pe[4] = {p.x, p.x_dot, p.theta, p.theta_dot};
    const CartPoleState& s = test.state[r];
    const CartPoleState& n = test.next_state[r];
    const double d[4] = {n.x - s.x, n.x_dot - s.x_dot, n.theta - s.theta,
                         n.theta_dot - s.theta_dot};
    const double tr[4] = {n.x, n.x_dot, n.theta, n.theta_dot};
    for (int k = 0; k < 4; ++k) {
      err[k] += (pe[k] - tr[k]) * (pe[k] - tr[k]);
      size[k] += d[k] * d[k];
    }
  }
  for (int k = 0; k < 4; ++k) {
    INFO("variable " << k << ": rms error / rms change = " << std::sqrt(err[k] / size[k]));
    CHECK(std::sqrt(err[k] / size[k]) < 0.1);
  }
  // batched model rollouts == a naive loop over PredictNextState, bit for bit
  GreedyNetPolicy policy(f.q);
  std::vector<RolloutLane> lanes;
  for (int r = 0; r < 700; r += 7)
    lanes.push_back({f.data.state[r], r % 3 == 0 ? -1 : (r % 3) - 1});
  RolloutOptions ro;
  ro.horizon = 40;
  ro.gamma = 0.9;
  ro.num_threads = 2;
  std::vector<RolloutOutcome> out, out1;
  REQUIRE(RunRollouts(ModelDynamics(m), policy, lanes, ro, &out));
  ro.num_threads = 1;
  REQUIRE(RunRollouts(ModelDynamics(m), policy, lanes, ro, &out1));
  for (size_t l = 0; l < lanes.size(); ++l) {
    CHECK(out[l].discounted_return == out1[l].discounted_return);
    CartPoleState s = lanes[l].start;
    double ret = 0, undisc = 0;
    int steps = 0;
    bool term = false;
    for (int k = 0; k < ro.horizon; ++k) {
      uint8_t a =
          lanes[l].first_action >= 0 && k == 0 ? static_cast<uint8_t>(lanes[l].first_action) : 0;
      if (k > 0 || lanes[l].first_action < 0) {
        const Observation o = ToObservation(s);
        policy.Act({&o.x, &o.x_dot, &o.theta, &o.theta_dot, 1}, &a, nullptr);
      }
      s = PredictNextState(m, s, a);
      const double rew = PaperReward(s.x, s.theta);
      ret += std::pow(ro.gamma, k) * rew;
      undisc += rew;
      ++steps;
      if (IsTerminal(s)) {
        term = true;
        break;
      }
    }
    CHECK(out[l].discounted_return == ret);
    CHECK(out[l].undiscounted_return == undisc);
    CHECK(out[l].steps == steps);
    CHECK(out[l].terminated == term);
  }
  // BSF targets through the model: terminal rows keep r, the rest differ from r
  TargetOptions o;
  o.algorithm = Algorithm::kBsf;
  o.horizon = 30;
  const auto t = ComputeTargets(f.data, &f.q, &m, o);
  for (size_t r = 0; r < f.data.size(); ++r) {
    if (f.data.terminated[r])
      CHECK(t[r] == f.data.reward[r]);
    else
      CHECK(t[r] > f.data.reward[r]);
  }
  CHECK_THROWS(ComputeTargets(f.data, &f.q, nullptr, o));
}

TEST_CASE("targets are identical for any thread count", "[core][nfq]") {
  const auto& f = Shared();
  TargetOptions o;
  o.algorithm = Algorithm::kBsfRealDyn;
  o.horizon = 200;
  o.num_threads = 1;
  const auto a = ComputeTargets(f.data, &f.q, nullptr, o);
  o.num_threads = 2;
  const auto b = ComputeTargets(f.data, &f.q, nullptr, o);
  CHECK(a == b);
}
