#include "experiment/policy_spec.h"

#include <stdexcept>

#include "experiment/job.h"
#include "store/atomic_file.h"

namespace qscope::experiment {

std::shared_ptr<const Policy> MakePolicy(const PolicySpec& spec) {
  if (!(spec.epsilon >= 0 && spec.epsilon <= 1)) {
    throw std::invalid_argument("MakePolicy: epsilon outside [0, 1]");
  }
  std::shared_ptr<const Policy> base;
  switch (spec.base) {
    case BasePolicy::kLeft:
      base = std::make_shared<PushLeftPolicy>();
      break;
    case BasePolicy::kAntiAngle:
      base = std::make_shared<AntiAnglePolicy>();
      break;
    case BasePolicy::kGreedyNet:
      base = std::make_shared<GreedyNetPolicy>(spec.net);
      break;
  }
  if (spec.epsilon > 0) return std::make_shared<EpsilonGreedyPolicy>(base, spec.epsilon);
  return base;
}

bool ParseBasePolicy(const std::string& name, BasePolicy* out) {
  if (name == "left") {
    *out = BasePolicy::kLeft;
  } else if (name == "anti-angle") {
    *out = BasePolicy::kAntiAngle;
  } else {
    return false;
  }
  return true;
}

QNetWeights ReadRunNet(const RunDirectory& run, int iteration, int retrain_seed) {
  if (iteration < 0 || iteration >= run.config().iterations ||
      !PathExists(run.IterationDir(iteration) + "/iteration.json")) {
    throw RequestError(RequestError::Reason::kIterationIncomplete, run.path(),
                       "iteration " + std::to_string(iteration) + " is not complete");
  }
  if (retrain_seed < 0) return run.ReadIteration(iteration, false).fit.net;
  if (!run.HasRetrain(iteration, retrain_seed)) {
    throw RequestError(RequestError::Reason::kNoRetrain, run.path(),
                       run.RetrainDir(iteration, retrain_seed));
  }
  return run.ReadRetrain(iteration, retrain_seed).fit.net;
}

}  // namespace qscope::experiment
