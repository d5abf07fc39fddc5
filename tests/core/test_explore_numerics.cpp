// The explorer's core numerics: the jump finder and disagreement runs against hand-made curves,
// recorded trajectories against the batched rollouts (same bits), 2-D grids against slices.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <memory>

#include "core/grid2d.h"
#include "core/policy.h"
#include "core/slice.h"
#include "core/slice_analysis.h"
#include "core/trajectory.h"

using namespace qscope;

namespace {
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

QNetWeights SmallNet(uint64_t seed) {
  Rng rng(seed);
  QNetWeights net;
  net.hidden = 16;
  for (int i = 0; i < 16 * 5; ++i) net.w1.push_back(2 * rng.UniformFloat() - 1);
  for (int i = 0; i < 16; ++i) net.b1.push_back(0.1f * (2 * rng.UniformFloat() - 1));
  for (int i = 0; i < 16; ++i) net.w2.push_back(2 * rng.UniformFloat() - 1);
  net.b2 = 0.1f;
  return net;
}
}  // namespace

TEST_CASE("FindLargestJumps lists the largest steps first, once per discontinuity",
          "[core][explore]") {
  std::vector<double> xs, left, right;
  for (int i = 0; i < 100; ++i) {
    xs.push_back(i * 0.1);
    left.push_back(i < 30 ? 0.0 : (i < 31 ? 5.0 : 10.0));  // a two-point ramp at 29..31
    right.push_back(i < 70 ? 1.0 : -2.0);                  // one step of 3 at 69 -> 70
  }
  const auto jumps = FindLargestJumps(xs, {left, right}, 5, 3);
  REQUIRE(jumps.size() == 2);  // the ramp's two 5-steps are one discontinuity
  CHECK(jumps[0].size == 5.0);
  CHECK(jumps[0].action == 0);
  CHECK(jumps[0].index == 29);
  CHECK(jumps[0].x0 == xs[29]);
  CHECK(jumps[0].x1 == xs[30]);
  CHECK(jumps[1].size == 3.0);
  CHECK(jumps[1].action == 1);
  CHECK(jumps[1].index == 69);
  // with no separation both steps of the ramp are listed
  CHECK(FindLargestJumps(xs, {left, right}, 5, 0).size() == 3);
  // NaN pairs are skipped
  left[50] = std::nan("");
  CHECK(FindLargestJumps(xs, {left}, 10, 1).size() == 2);
}

TEST_CASE("FindDisagreements returns the runs where two action strips differ", "[core][explore]") {
  const std::vector<uint8_t> a = {0, 0, 1, 1, 1, 0, 0, 1};
  const std::vector<uint8_t> b = {0, 1, 0, 1, 0, 0, 1, 0};
  const auto runs = FindDisagreements(a, b);
  REQUIRE(runs.size() == 3);
  CHECK(runs[0].begin == 1);
  CHECK(runs[0].end == 3);
  CHECK(runs[1].begin == 4);
  CHECK(runs[1].end == 5);
  CHECK(runs[2].begin == 6);
  CHECK(runs[2].end == 8);
  CHECK(FindDisagreements(a, a).empty());
}

TEST_CASE("RecordTrajectory returns the rollout's Q-value bit for bit", "[core][explore]") {
  SliceSpec spec;
  spec.points = 41;
  const auto starts = SliceStarts(spec);
  QValueOptions qo;
  qo.horizon = 300;
  const auto net = std::make_shared<GreedyNetPolicy>(SmallNet(3));
  const AntiAnglePolicy anti;
  for (const Policy* p :
       {static_cast<const Policy*>(&anti), static_cast<const Policy*>(net.get())}) {
    const QValues q = ComputeQValues(*p, starts, qo);
    for (size_t i = 0; i < starts.size(); ++i) {
      for (int a = 0; a < 2; ++a) {
        TrajectoryOptions to;
        to.max_steps = qo.horizon;
        const Trajectory t = RecordTrajectory(*p, starts[i], a, to);
        REQUIRE(t.steps() > 0);
        CHECK(t.actions[0] == a);
        CHECK(t.states.size() == t.actions.size() + 1);
        CHECK(SameBits(t.discounted.back(), a == 0 ? q.q_left[i] : q.q_right[i]));
        CHECK(t.steps() == (a == 0 ? q.steps_left[i] : q.steps_right[i]));
        CHECK(t.terminated == IsTerminal(t.states.back()));
      }
    }
  }
}

TEST_CASE("RecordTrajectory follows a stochastic rollout lane's stream", "[core][explore]") {
  SliceSpec spec;
  spec.points = 9;
  const auto starts = SliceStarts(spec);
  auto base = std::make_shared<AntiAnglePolicy>();
  EpsilonGreedyPolicy eps(base, 0.2);
  QValueOptions qo;
  qo.horizon = 200;
  qo.samples = 1;
  qo.seed = 77;
  const QValues q = ComputeQValues(eps, starts, qo);
  for (size_t i = 0; i < starts.size(); ++i) {
    TrajectoryOptions to;
    to.max_steps = qo.horizon;
    to.lane_seed = DeriveSeed(qo.seed, {static_cast<uint64_t>(i * 2 + 1)});
    const Trajectory t = RecordTrajectory(eps, starts[i], 1, to);
    CHECK(SameBits(t.discounted.back(), q.q_right[i]));
  }
}

TEST_CASE("GridStarts rows are slices along x and GridValues picks the quantity",
          "[core][explore]") {
  GridSpec g;
  g.nx = 7;
  g.ny = 5;
  g.fixed.x = 0.1;
  const auto starts = GridStarts(g);
  REQUIRE(starts.size() == 35);
  SliceSpec row;
  row.sweep = g.x_var;
  row.lo = g.x_lo;
  row.hi = g.x_hi;
  row.points = g.nx;
  row.fixed = g.fixed;
  row.fixed.theta_dot = Linspace(g.y_lo, g.y_hi, g.ny)[3];
  const auto rs = SliceStarts(row);
  for (int ix = 0; ix < g.nx; ++ix) {
    CHECK(SameBits(starts[3 * g.nx + ix].theta, rs[ix].theta));
    CHECK(SameBits(starts[3 * g.nx + ix].theta_dot, rs[ix].theta_dot));
    CHECK(starts[3 * g.nx + ix].x == 0.1);
  }
  QValueOptions qo;
  qo.horizon = 100;
  const QValues q = ComputeQValues(AntiAnglePolicy(), starts, qo);
  const auto vmax = GridValues(q, GridQuantity::kQMax);
  const auto act = GridValues(q, GridQuantity::kGreedyAction);
  const auto len = GridValues(q, GridQuantity::kEpisodeLength);
  for (size_t i = 0; i < starts.size(); ++i) {
    CHECK(vmax[i] == static_cast<float>(std::max(q.q_left[i], q.q_right[i])));
    CHECK(act[i] == (q.q_right[i] > q.q_left[i] ? 1.0f : 0.0f));
    CHECK(len[i] == static_cast<float>(act[i] ? q.steps_right[i] : q.steps_left[i]));
  }
  const auto coarse = CoarseGridIndices(g, 3, 3);
  // every 3rd of 7 columns (0, 3, 6), every 2nd of 5 rows (0, 2, 4)
  REQUIRE(coarse.size() == 9);
  CHECK(coarse[0] == 0);
  CHECK(coarse[1] == 3);
  CHECK(coarse[2] == 6);
  CHECK(coarse[3] == 14);
  CHECK(coarse.back() == 34);
  g.y_var = g.x_var;
  CHECK_THROWS(GridStarts(g));
}
