// Learned dynamics for BSF-NFQ: a transition model M learned from the data set's transitions,
// and batched, deterministic K-step rollouts through it (eq. (2) of the paper).
//
// Our choices where the paper is silent (documented defaults):
//  - M is four 5-64-1 ReLU nets, one per state variable, each predicting that variable's
//    change s'_k - s_k from (s, a). Inputs and outputs are standardised with the data set's
//    mean and standard deviation. Each net is fitted exactly like a Q-net (FitMlp defaults:
//    Adam, batch 100, 70/30 split, patience 50, cap 2000) on all transitions of the data set.
//  - R is the paper's analytic reward evaluated on the predicted next state (no reward net):
//    the reward is a known function of the state, so learning it would only add error.
//  - Termination is decided on the predicted states with CartPole's box (IsTerminal).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/cartpole.h"
#include "core/dataset.h"
#include "core/policy.h"
#include "core/qnet_kernel.h"
#include "core/rollout.h"
#include "core/train.h"

namespace qscope {

struct TransitionModel {
  // One net per state variable (x, x_dot, theta, theta_dot) on standardised (s, a).
  std::array<QNetWeights, 4> delta_nets;
  std::array<double, 5> input_mean{};   // of (x, x_dot, theta, theta_dot, action)
  std::array<double, 5> input_scale{};  // standard deviations (1 where a column is constant)
  std::array<double, 4> delta_mean{};   // of s' - s
  std::array<double, 4> delta_scale{};

  bool IsConsistent() const;
};

// Fits the model on every transition of `dataset`. Net k uses fit seed DeriveSeed(seed, {k});
// the other fit options come from `fit` (its seed is ignored). `fits`, if given, receives the
// four fit results (curves, epochs).
TransitionModel FitTransitionModel(const TransitionDataset& dataset, const FitOptions& fit,
                                   uint64_t seed, std::vector<FitResult>* fits = nullptr);

// One predicted step: s + delta(s, a), the same arithmetic as the batched rollouts.
CartPoleState PredictNextState(const TransitionModel& model, const CartPoleState& s, int action);

// The model as the rollout engine's dynamics: RunRollouts(ModelDynamics(model), ...) runs the
// same lanes, options, discounting, termination rule and outcome fields as CartPole's equations
// (rollout.h). Each lane's arithmetic is that of PredictNextState, independent of its block.
class ModelDynamics final : public BatchDynamics {
 public:
  // Throws std::invalid_argument when the model is not consistent.
  explicit ModelDynamics(TransitionModel model);
  void Step(const StateBatch& states, const uint8_t* actions) const override;

 private:
  TransitionModel model_;
};

}  // namespace qscope
