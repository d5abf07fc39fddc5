// Rollouts and Q-slices: against Gymnasium's reference slices, against a naive scalar loop,
// and for independence from the thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/cartpole_step.h"
#include "core/evaluate.h"
#include "core/policy.h"
#include "core/rollout.h"
#include "core/slice.h"
#include "support/csv.h"
#include "support/random_net.h"

using namespace qscope;
using qscope::test::RandomNet;
using qscope::test::ReadCsv;
using qscope::test::ReferencePath;

namespace {

// The definition, written as plainly as possible: the reference for the batched engine.
double NaiveQ(const CartPoleState& start, int first_action, int (*pi)(const Observation&),
              int horizon, double gamma) {
  CartPoleState s = start;
  double q = 0;
  for (int k = 0; k < horizon; ++k) {
    const int a = k == 0 ? first_action : pi(ToObservation(s));
    s = Step(s, a);
    q += std::pow(gamma, k) * PaperReward(s.x, s.theta);
    if (IsTerminal(s)) break;
  }
  return q;
}

int AntiAngle(const Observation& o) { return o.theta > 0 ? 1 : 0; }
int Left(const Observation&) { return 0; }

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("Linspace is numpy.linspace", "[core][slice]") {
  const auto csv = ReadCsv(ReferencePath("qslice_left_x0_xd0_td0.csv"));
  const auto theta = Linspace(-kThetaThreshold, kThetaThreshold, 1001);
  REQUIRE(csv.rows.size() == 1001);
  for (size_t i = 0; i < theta.size(); ++i) REQUIRE(SameBits(theta[i], csv.At(i, "theta")));
}

TEST_CASE("Q-slices of the simple policies match Gymnasium's within 1e-9", "[core][slice]") {
  struct Case {
    const char* file;
    std::shared_ptr<Policy> policy;
  };
  for (const Case& c :
       {Case{"qslice_left_x0_xd0_td0.csv", std::make_shared<PushLeftPolicy>()},
        Case{"qslice_antiangle_x0_xd0_td0.csv", std::make_shared<AntiAnglePolicy>()}}) {
    INFO(c.file);
    const auto csv = ReadCsv(ReferencePath(c.file));
    SliceSpec spec;
    spec.points = 1001;
    const auto starts = SliceStarts(spec);
    const QValues q = ComputeQValues(*c.policy, starts, QValueOptions{});
    double worst = 0;
    for (size_t i = 0; i < starts.size(); ++i) {
      worst = std::max(worst, std::abs(q.q_left[i] - csv.At(i, "q_left")));
      worst = std::max(worst, std::abs(q.q_right[i] - csv.At(i, "q_right")));
    }
    CHECK(worst <= 1e-9);
  }
}

TEST_CASE("batched rollouts equal a naive scalar loop bit for bit", "[core][rollout]") {
  SliceSpec spec;
  spec.points = 777;  // not a multiple of the block or tile sizes
  spec.fixed = {0.3, -0.2, 0, 0.4};
  const auto starts = SliceStarts(spec);
  QValueOptions opt;
  opt.horizon = 300;
  opt.gamma = 0.97;
  const QValues q = ComputeQValues(AntiAnglePolicy{}, starts, opt);
  const QValues ql = ComputeQValues(PushLeftPolicy{}, starts, opt);
  for (size_t i = 0; i < starts.size(); ++i) {
    REQUIRE(SameBits(q.q_left[i], NaiveQ(starts[i], 0, AntiAngle, 300, 0.97)));
    REQUIRE(SameBits(q.q_right[i], NaiveQ(starts[i], 1, AntiAngle, 300, 0.97)));
    REQUIRE(SameBits(ql.q_right[i], NaiveQ(starts[i], 1, Left, 300, 0.97)));
  }
}

TEST_CASE("rollout results do not depend on the thread count", "[core][rollout]") {
  auto net = std::make_shared<GreedyNetPolicy>(RandomNet(3));
  EpsilonGreedyPolicy eps(net, 0.1);
  SliceSpec spec;
  spec.points = 600;
  const auto starts = SliceStarts(spec);
  QValueOptions opt;
  opt.horizon = 200;
  opt.samples = 3;
  opt.seed = 11;
  opt.num_threads = 1;
  const QValues one = ComputeQValues(eps, starts, opt);
  for (int threads : {2, 3, 5}) {
    opt.num_threads = threads;
    const QValues many = ComputeQValues(eps, starts, opt);
    for (size_t i = 0; i < starts.size(); ++i) {
      REQUIRE(SameBits(one.q_left[i], many.q_left[i]));
      REQUIRE(SameBits(one.q_right[i], many.q_right[i]));
      REQUIRE(SameBits(one.sem_right[i], many.sem_right[i]));
    }
  }
  // a lane's draws depend on its own index only: the first points agree in a shorter job
  const std::vector<CartPoleState> head(starts.begin(), starts.begin() + 50);
  const QValues part = ComputeQValues(eps, head, opt);
  for (size_t i = 0; i < head.size(); ++i) REQUIRE(SameBits(part.q_left[i], one.q_left[i]));
}

TEST_CASE("epsilon-greedy: epsilon 0 is the base policy, noise gives a standard error",
          "[core][policy]") {
  auto base = std::make_shared<AntiAnglePolicy>();
  SliceSpec spec;
  spec.points = 101;
  const auto starts = SliceStarts(spec);
  QValueOptions opt;
  opt.samples = 20;
  const QValues plain = ComputeQValues(*base, starts, opt);
  const QValues zero = ComputeQValues(EpsilonGreedyPolicy(base, 0.0), starts, opt);
  for (size_t i = 0; i < starts.size(); ++i) REQUIRE(SameBits(plain.q_left[i], zero.q_left[i]));
  CHECK(zero.samples == 1);
  const QValues noisy = ComputeQValues(EpsilonGreedyPolicy(base, 0.05), starts, opt);
  CHECK(noisy.samples == 20);
  double sem = 0, diff = 0;
  for (size_t i = 0; i < starts.size(); ++i) {
    sem += noisy.sem_left[i];
    diff += std::abs(noisy.q_left[i] - plain.q_left[i]);
  }
  CHECK(sem > 0);
  CHECK(diff > 0);
}

TEST_CASE("greedy-net policy follows the fast kernel, ties go to action 0", "[core][policy]") {
  QNetWeights net = RandomNet(5);
  GreedyNetPolicy greedy(net);
  std::vector<float> x(100), xd(100), th(100), thd(100);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    x[i] = 4 * rng.UniformFloat() - 2;
    xd[i] = 4 * rng.UniformFloat() - 2;
    th[i] = 0.4f * rng.UniformFloat() - 0.2f;
    thd[i] = 4 * rng.UniformFloat() - 2;
  }
  std::vector<uint8_t> actions(100);
  greedy.Act({x.data(), xd.data(), th.data(), thd.data(), 100}, actions.data(), nullptr);
  int agree = 0, decided = 0;
  for (int i = 0; i < 100; ++i) {
    const float in0[5] = {x[i], xd[i], th[i], thd[i], 0}, in1[5] = {x[i], xd[i], th[i], thd[i], 1};
    const float q0 = EvaluateQPlain(net, in0), q1 = EvaluateQPlain(net, in1);
    if (std::abs(q1 - q0) < 1e-4f) continue;  // summation order may flip near-ties
    ++decided;
    agree += actions[i] == (q1 > q0 ? 1 : 0);
  }
  CHECK(decided > 80);
  CHECK(agree == decided);
  // a net whose action weight and output do not separate the actions always picks 0
  QNetWeights flat = net;
  for (int j = 0; j < flat.hidden; ++j) flat.w1[j * 5 + 4] = 0;
  GreedyNetPolicy tie(flat);
  tie.Act({x.data(), xd.data(), th.data(), thd.data(), 100}, actions.data(), nullptr);
  for (int i = 0; i < 100; ++i) REQUIRE(actions[i] == 0);
}

TEST_CASE("fast Q kernel agrees with the plain forward pass", "[core][qnet]") {
  for (int hidden : {64, 7, 1}) {
    QNetWeights net = RandomNet(9 + hidden, hidden);
    const int n = 103;
    std::vector<float> x(n), xd(n), th(n), thd(n), q0(n), q1(n);
    Rng rng(2);
    for (int i = 0; i < n; ++i) {
      x[i] = 4 * rng.UniformFloat() - 2;
      xd[i] = 6 * rng.UniformFloat() - 3;
      th[i] = 0.4f * rng.UniformFloat() - 0.2f;
      thd[i] = 7 * rng.UniformFloat() - 3.5f;
    }
    EvaluateQBothActions(net, n, x.data(), xd.data(), th.data(), thd.data(), q0.data(), q1.data());
    for (int i = 0; i < n; ++i) {
      const float in0[5] = {x[i], xd[i], th[i], thd[i], 0},
                  in1[5] = {x[i], xd[i], th[i], thd[i], 1};
      REQUIRE(q0[i] == Approx(EvaluateQPlain(net, in0)).margin(1e-5).epsilon(1e-5));
      REQUIRE(q1[i] == Approx(EvaluateQPlain(net, in1)).margin(1e-5).epsilon(1e-5));
    }
  }
}

TEST_CASE("rollouts stop at the terminal transition and respect the horizon", "[core][rollout]") {
  // from the edge of the box, pushing outwards terminates on the first step with its reward
  const CartPoleState edge{2.4, 1.0, 0.0, 0.0};
  std::vector<RolloutOutcome> out;
  RolloutOptions opt;
  opt.horizon = 50;
  RunRollouts(PushLeftPolicy{}, {{edge, 1}}, opt, &out);
  REQUIRE(out.size() == 1);
  CHECK(out[0].terminated);
  CHECK(out[0].steps == 1);
  const CartPoleState next = Step(edge, 1);
  CHECK(out[0].discounted_return == PaperReward(next.x, next.theta));
  // a balanced start under anti-angle survives a short horizon
  RunRollouts(AntiAnglePolicy{}, {{CartPoleState{}, -1}}, opt, &out);
  CHECK_FALSE(out[0].terminated);
  CHECK(out[0].steps == 50);
}

TEST_CASE("cancellation stops a rollout job", "[core][rollout]") {
  std::atomic<bool> cancel{true};
  RolloutOptions opt;
  opt.cancel = &cancel;
  std::vector<RolloutLane> lanes(5000, RolloutLane{CartPoleState{}, 0});
  std::vector<RolloutOutcome> out;
  CHECK_FALSE(RunRollouts(AntiAnglePolicy{}, lanes, opt, &out));
}

TEST_CASE("policy evaluation: summary statistics agree with the episodes", "[core][evaluate]") {
  EvaluationOptions opt;
  opt.num_episodes = 200;
  opt.max_steps = 1000;
  std::vector<RolloutOutcome> episodes;
  const EvaluationSummary left = EvaluatePolicy(PushLeftPolicy{}, opt, &episodes);
  REQUIRE(episodes.size() == 200);
  CHECK_FALSE(left.successful);
  CHECK(left.fraction_full == 0);
  CHECK(left.mean_length < 20);  // pushing left topples within a few dozen steps
  double sum = 0;
  for (const auto& e : episodes) {
    CHECK(e.terminated);
    sum += e.undiscounted_return;
  }
  CHECK(left.mean_return == Approx(sum / 200));
  CHECK(left.min_return <= left.mean_return);
  CHECK(left.max_return >= left.mean_return);
  // same seed, same result; evaluation is independent of the thread count
  opt.num_threads = 1;
  const EvaluationSummary again = EvaluatePolicy(AntiAnglePolicy{}, opt);
  opt.num_threads = 2;
  const EvaluationSummary twice = EvaluatePolicy(AntiAnglePolicy{}, opt);
  CHECK(SameBits(again.mean_return, twice.mean_return));
  CHECK(again.mean_length > left.mean_length);
}
