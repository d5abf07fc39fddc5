// The one rollout engine over every dynamics it serves (CartPole's equations, a learned model,
// a toy drift): each lane against a naive scalar loop over the same step, bit for bit, with
// stochastic policies and fixed first actions; the first-step rule; non-finite states.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>

#include "core/cartpole_step.h"
#include "core/model.h"
#include "core/policy.h"
#include "core/rollout.h"
#include "support/random_net.h"

using namespace qscope;
using qscope::test::RandomNet;

namespace {

using StepFn = std::function<CartPoleState(const CartPoleState&, int action)>;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// One lane by the definition: a fixed first action takes no draw, every other step asks the
// policy with the lane's own stream; a terminal or non-finite arrival ends the lane.
RolloutOutcome NaiveLane(const StepFn& step, const Policy& policy, const RolloutLane& lane,
                         int horizon, double gamma, uint64_t lane_seed) {
  Rng rng(lane_seed);
  CartPoleState s = lane.start;
  RolloutOutcome o;
  for (int k = 0; k < horizon; ++k) {
    uint8_t a = 0;
    if (k == 0 && lane.first_action >= 0) {
      a = static_cast<uint8_t>(lane.first_action);
    } else {
      const Observation ob = ToObservation(s);
      policy.Act({&ob.x, &ob.x_dot, &ob.theta, &ob.theta_dot, 1}, &a, &rng);
    }
    s = step(s, a);
    const double r = PaperReward(s.x, s.theta);
    o.discounted_return = o.discounted_return + std::pow(gamma, k) * r;
    o.undiscounted_return = o.undiscounted_return + r;
    o.steps = k + 1;
    if (IsTerminal(s) || !std::isfinite(s.x + s.x_dot + s.theta + s.theta_dot)) {
      o.terminated = true;
      break;
    }
  }
  return o;
}

// Runs `lanes` through the engine and checks every lane against NaiveLane.
void RequireEngineMatchesNaive(const BatchDynamics& dynamics, const StepFn& step,
                               const Policy& policy, const std::vector<RolloutLane>& lanes,
                               const RolloutOptions& options) {
  std::vector<RolloutOutcome> out;
  REQUIRE(RunRollouts(dynamics, policy, lanes, options, &out));
  REQUIRE(out.size() == lanes.size());
  for (size_t l = 0; l < lanes.size(); ++l) {
    INFO("lane " << l << ", first action " << lanes[l].first_action);
    const RolloutOutcome n = NaiveLane(step, policy, lanes[l], options.horizon, options.gamma,
                                       DeriveSeed(options.seed, {static_cast<uint64_t>(l)}));
    REQUIRE(SameBits(out[l].discounted_return, n.discounted_return));
    REQUIRE(SameBits(out[l].undiscounted_return, n.undiscounted_return));
    REQUIRE(out[l].steps == n.steps);
    REQUIRE(out[l].terminated == n.terminated);
  }
}

// Near-balanced starts with every kind of first action (more lanes than one engine block).
std::vector<RolloutLane> MixedLanes(int n, uint64_t seed) {
  Rng rng(seed);
  std::vector<RolloutLane> lanes(n);
  for (int i = 0; i < n; ++i) {
    lanes[i].start = {rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.1, 0.1),
                      rng.Uniform(-0.5, 0.5)};
    lanes[i].first_action = i % 3 - 1;  // -1 (policy), 0, 1
  }
  return lanes;
}

// A learned-model stand-in: random delta nets, identity standardisation, small steps.
TransitionModel RandomModel(uint64_t seed, double step_scale = 0.01) {
  TransitionModel m;
  for (int k = 0; k < 4; ++k) m.delta_nets[k] = RandomNet(seed + k, 8);
  m.input_mean.fill(0);
  m.input_scale.fill(1);
  m.delta_mean.fill(0);
  m.delta_scale.fill(step_scale);
  return m;
}

// A toy transition unlike both real ones: the cart drifts with the action, the pole follows.
class DriftDynamics final : public BatchDynamics {
 public:
  static CartPoleState StepOne(const CartPoleState& s, int action) {
    CartPoleState n = s;
    n.x = s.x + (action == 1 ? 0.05 : -0.05);
    n.theta = s.theta + 0.01 * s.x;
    return n;
  }
  void Step(const StateBatch& s, const uint8_t* actions) const override {
    for (int i = 0; i < s.size; ++i) {
      const CartPoleState n = StepOne({s.x[i], s.x_dot[i], s.theta[i], s.theta_dot[i]}, actions[i]);
      s.x[i] = n.x;
      s.theta[i] = n.theta;
    }
  }
};

}  // namespace

TEST_CASE("one engine: every dynamics equals a naive loop lane by lane", "[core][rollout]") {
  const auto net = std::make_shared<GreedyNetPolicy>(RandomNet(21));
  const EpsilonGreedyPolicy eps(net, 0.2);
  const AntiAnglePolicy anti;
  const TransitionModel model = RandomModel(4);
  const std::vector<RolloutLane> lanes = MixedLanes(1100, 8);
  RolloutOptions options;
  options.horizon = 120;
  options.gamma = 0.95;
  options.seed = 5;
  options.num_threads = 2;
  struct Case {
    const char* name;
    std::unique_ptr<BatchDynamics> dynamics;
    StepFn step;
  };
  Case cases[3] = {
      {"cartpole", std::make_unique<CartPoleDynamics>(),
       [](const CartPoleState& s, int a) { return Step(s, a); }},
      {"model", std::make_unique<ModelDynamics>(model),
       [&](const CartPoleState& s, int a) { return PredictNextState(model, s, a); }},
      {"drift", std::make_unique<DriftDynamics>(), &DriftDynamics::StepOne},
  };
  for (const Case& c : cases) {
    for (const Policy* policy :
         {static_cast<const Policy*>(&anti), static_cast<const Policy*>(net.get()),
          static_cast<const Policy*>(&eps)}) {
      INFO(c.name << " dynamics, policy " << policy->Describe());
      RequireEngineMatchesNaive(*c.dynamics, c.step, *policy, lanes, options);
    }
  }
}

TEST_CASE("first-step rule: a fixed first action draws nothing, for both dynamics",
          "[core][rollout]") {
  // epsilon 1: every policy step is one uniform plus one random bit, so a lane's actions show
  // exactly where its stream started
  const EpsilonGreedyPolicy coin(std::make_shared<PushLeftPolicy>(), 1.0);
  const TransitionModel model = RandomModel(9);
  const CartPoleDynamics cartpole;
  const ModelDynamics learned(model);
  RolloutOptions options;
  options.horizon = 2;
  options.seed = 3;
  for (const BatchDynamics* dynamics : {static_cast<const BatchDynamics*>(&cartpole),
                                        static_cast<const BatchDynamics*>(&learned)}) {
    for (int first : {0, 1}) {
      // the second action of a fixed lane is the first draw of its stream
      std::vector<RolloutLane> lanes(64, RolloutLane{CartPoleState{}, first});
      std::vector<RolloutOutcome> out;
      REQUIRE(RunRollouts(*dynamics, coin, lanes, options, &out));
      for (size_t l = 0; l < lanes.size(); ++l) {
        Rng rng(DeriveSeed(options.seed, {static_cast<uint64_t>(l)}));
        rng.Uniform();
        const int second = static_cast<int>(rng.Bit());
        const StepFn step = dynamics == &cartpole
                                ? StepFn([](const CartPoleState& s, int a) { return Step(s, a); })
                                : StepFn([&](const CartPoleState& s, int a) {
                                    return PredictNextState(model, s, a);
                                  });
        const CartPoleState s2 = step(step(CartPoleState{}, first), second);
        const CartPoleState s1 = step(CartPoleState{}, first);
        const double expected =
            PaperReward(s1.x, s1.theta) + options.gamma * PaperReward(s2.x, s2.theta);
        REQUIRE(out[l].steps == 2);
        REQUIRE(SameBits(out[l].discounted_return, expected));
      }
    }
  }
}

TEST_CASE("non-finite states end a lane under both dynamics", "[core][rollout]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  RolloutOptions options;
  options.horizon = 50;
  // CartPole: a NaN velocity makes theta NaN, which the termination box alone never catches
  const std::vector<RolloutLane> lanes = {
      {{0, 0, 0, nan}, -1}, {{0, nan, 0, 0}, 1}, {{0, 0, 0, inf}, 0}, {{0, 0, 0.01, 0}, -1}};
  std::vector<RolloutOutcome> out;
  REQUIRE(RunRollouts(AntiAnglePolicy{}, lanes, options, &out));
  for (int l = 0; l < 3; ++l) {
    INFO("lane " << l);
    CHECK(out[l].terminated);
    CHECK(out[l].steps == 1);
  }
  CHECK(out[3].steps > 1);  // a finite start is not affected
  // a learned model that diverges in theta_dot alone: x and theta stay inside the box, so only
  // the finiteness test can end the lane (otherwise NaN inputs would carry it to the horizon)
  TransitionModel wild = RandomModel(2);
  wild.delta_mean[3] = inf;
  REQUIRE(
      RunRollouts(ModelDynamics(wild), PushLeftPolicy{}, {{CartPoleState{}, -1}}, options, &out));
  CHECK(out[0].terminated);
  CHECK(out[0].steps == 1);
  // and a NaN start under the model ends at once too
  REQUIRE(RunRollouts(ModelDynamics(RandomModel(2)), PushLeftPolicy{}, {{{nan, 0, 0, 0}, -1}},
                      options, &out));
  CHECK(out[0].terminated);
  CHECK(out[0].steps == 1);
}

TEST_CASE("model rollouts with a stochastic policy do not depend on the thread count",
          "[core][rollout]") {
  const EpsilonGreedyPolicy eps(std::make_shared<GreedyNetPolicy>(RandomNet(6)), 0.1);
  const ModelDynamics learned(RandomModel(12));
  const auto lanes = MixedLanes(1500, 2);
  RolloutOptions options;
  options.horizon = 60;
  options.seed = 17;
  options.num_threads = 1;
  std::vector<RolloutOutcome> one, many;
  REQUIRE(RunRollouts(learned, eps, lanes, options, &one));
  options.num_threads = 3;
  REQUIRE(RunRollouts(learned, eps, lanes, options, &many));
  for (size_t l = 0; l < lanes.size(); ++l) {
    REQUIRE(SameBits(one[l].discounted_return, many[l].discounted_return));
    REQUIRE(one[l].steps == many[l].steps);
  }
}

TEST_CASE("the engine rejects bad settings and inconsistent models", "[core][rollout]") {
  std::vector<RolloutOutcome> out;
  RolloutOptions options;
  options.horizon = 0;
  CHECK_THROWS_AS(RunRollouts(PushLeftPolicy{}, {{CartPoleState{}, 0}}, options, &out),
                  std::invalid_argument);
  options.horizon = 10;
  options.gamma = 1.5;
  CHECK_THROWS_AS(RunRollouts(PushLeftPolicy{}, {{CartPoleState{}, 0}}, options, &out),
                  std::invalid_argument);
  TransitionModel broken = RandomModel(1);
  broken.delta_scale[2] = 0;
  CHECK_THROWS_AS(ModelDynamics(broken), std::invalid_argument);
}
