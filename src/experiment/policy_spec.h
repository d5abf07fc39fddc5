// One way to build a policy from a description: the simple policies of the paper or the greedy
// policy of a Q-net, optionally epsilon-greedy. The command line (--policy, --run, --epsilon),
// `reproduce` and the explorer describe their policies as a PolicySpec and call MakePolicy.
#pragma once

#include <memory>
#include <string>

#include "core/policy.h"
#include "core/qnet_kernel.h"
#include "store/run_dir.h"

namespace qscope::experiment {

enum class BasePolicy {
  kLeft,       // always push left (PushLeftPolicy)
  kAntiAngle,  // push towards the lean (AntiAnglePolicy)
  kGreedyNet,  // greedy w.r.t. `net` (GreedyNetPolicy)
};

struct PolicySpec {
  BasePolicy base = BasePolicy::kLeft;
  QNetWeights net;     // kGreedyNet only
  double epsilon = 0;  // in [0, 1]; > 0 wraps the base in EpsilonGreedyPolicy
};

// The policy a spec describes. Throws std::invalid_argument for an epsilon outside [0, 1] or an
// inconsistent net.
std::shared_ptr<const Policy> MakePolicy(const PolicySpec& spec);

// "left" / "anti-angle" (the net-free bases); false for anything else.
bool ParseBasePolicy(const std::string& name, BasePolicy* out);

// The Q-net a run-based spec names: iteration i's fitted net, or with retrain_seed >= 0 the net
// retrained from its targets with that seed index. Throws RequestError (kIterationIncomplete,
// kNoRetrain) when it is not in the run, StoreError for damaged files.
QNetWeights ReadRunNet(const RunDirectory& run, int iteration, int retrain_seed = -1);

}  // namespace qscope::experiment
