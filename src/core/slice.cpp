#include "core/slice.h"

#include <cmath>
#include <stdexcept>

#include "core/rollout.h"

namespace qscope {

std::vector<double> Linspace(double lo, double hi, int n) {
  std::vector<double> v(n);
  if (n == 1) {
    v[0] = lo;
    return v;
  }
  const double step = (hi - lo) / (n - 1);
  for (int i = 0; i < n; ++i) v[i] = i * step + lo;
  if (n > 1) v[n - 1] = hi;
  return v;
}

void DefaultSweepRange(StateVariable v, double* lo, double* hi) {
  switch (v) {
    case StateVariable::kX:
      *lo = -kXThreshold;
      *hi = kXThreshold;
      return;
    case StateVariable::kXDot:
      *lo = -3.0;
      *hi = 3.0;
      return;
    case StateVariable::kTheta:
      *lo = -kThetaThreshold;
      *hi = kThetaThreshold;
      return;
    case StateVariable::kThetaDot:
      *lo = -3.5;
      *hi = 3.5;
      return;
  }
}

std::vector<CartPoleState> SliceStarts(const SliceSpec& spec) {
  const auto values = Linspace(spec.lo, spec.hi, spec.points);
  std::vector<CartPoleState> starts(values.size(), spec.fixed);
  for (size_t i = 0; i < values.size(); ++i) StateComponent(starts[i], spec.sweep) = values[i];
  return starts;
}

QValues ComputeQValues(const Policy& policy, const std::vector<CartPoleState>& starts,
                       const QValueOptions& options) {
  if (options.samples < 1) throw std::invalid_argument("ComputeQValues: samples < 1");
  const int m = policy.IsStochastic() ? options.samples : 1;
  const size_t n = starts.size();
  std::vector<RolloutLane> lanes(n * 2 * m);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < m; ++j) lanes[(i * 2 + a) * m + j] = {starts[i], a};
    }
  }
  const RolloutOptions ro{options, options.seed};
  std::vector<RolloutOutcome> out;
  QValues q;
  q.complete = RunRollouts(policy, lanes, ro, &out);
  q.samples = m;
  q.total_steps = CountSteps(out);
  q.q_left.resize(n);
  q.q_right.resize(n);
  q.sem_left.assign(n, 0.0);
  q.sem_right.assign(n, 0.0);
  q.steps_left.resize(n);
  q.steps_right.resize(n);
  for (size_t i = 0; i < n; ++i) {
    for (int a = 0; a < 2; ++a) {
      const RolloutOutcome* o = &out[(i * 2 + a) * m];
      double sum = 0, steps = 0;
      for (int j = 0; j < m; ++j) {
        sum += o[j].discounted_return;
        steps += o[j].steps;
      }
      const double mean = sum / m;
      double sem = 0;
      if (m > 1) {
        double var = 0;
        for (int j = 0; j < m; ++j)
          var += (o[j].discounted_return - mean) * (o[j].discounted_return - mean);
        sem = std::sqrt(var / (m - 1) / m);
      }
      (a == 0 ? q.q_left : q.q_right)[i] = mean;
      (a == 0 ? q.sem_left : q.sem_right)[i] = sem;
      (a == 0 ? q.steps_left : q.steps_right)[i] = steps / m;
    }
  }
  return q;
}

}  // namespace qscope
