#include "core/adam.h"

#include <cmath>

namespace qscope {

Adam::Adam(int num_parameters, const AdamOptions& options)
    : options_(options),
      m_(Eigen::VectorXf::Zero(num_parameters)),
      v_(Eigen::VectorXf::Zero(num_parameters)) {}

void Adam::Step(Eigen::VectorXf* params, const Eigen::VectorXf& grad) {
  ++t_;
  beta1_power_ *= options_.beta1;
  beta2_power_ *= options_.beta2;
  const float lr_t =
      static_cast<float>(options_.learning_rate * std::sqrt(1 - beta2_power_) / (1 - beta1_power_));
  const float b1 = static_cast<float>(options_.beta1), b2 = static_cast<float>(options_.beta2);
  const float eps = static_cast<float>(options_.epsilon);
  float* p = params->data();
  float* m = m_.data();
  float* v = v_.data();
  const float* g = grad.data();
  const int n = static_cast<int>(m_.size());
  for (int k = 0; k < n; ++k) {
    m[k] = b1 * m[k] + (1.0f - b1) * g[k];
    v[k] = b2 * v[k] + (1.0f - b2) * (g[k] * g[k]);
    p[k] -= lr_t * m[k] / (std::sqrt(v[k]) + eps);
  }
}

}  // namespace qscope
