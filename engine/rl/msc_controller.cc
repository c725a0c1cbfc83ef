#include "engine/rl/msc_controller.h"

#include "engine/core/check.h"
#include "engine/sim/batch_env.h"

namespace lemca::rl {

MscController::MscController(const MscPolicy& policy, bool monitors)
    : policy_(&policy), monitors_(monitors && policy.shape().num_modes > 1) {
  LEMCA_CHECK(!monitors_ || policy.has_monitors(), "a multi-mode policy needs monitors");
}

MscController::MscController(std::unique_ptr<MscPolicy> policy, bool monitors)
    : MscController(*policy, monitors) {
  owned_ = std::move(policy);
}

void MscController::Act(const BatchEnv& env, float* actions, int32_t* next_modes) {
  const int E = env.num_envs();
  obs_.resize(static_cast<size_t>(E) * policy_->net_obs_dim());
  modes_.assign(env.modes().begin(), env.modes().end());
  policy_->NormalizeObs(env.obs().data(), modes_.data(), E, obs_.data());
  policy_->Act(obs_.data(), modes_.data(), E, nullptr, nullptr, actions, nullptr);
  if (!monitors_) return;
  const float* mpriv = nullptr;
  if (policy_->privileged_monitors()) {
    mpriv_.resize(static_cast<size_t>(E) * policy_->shape().priv_dim);
    policy_->NormalizeMonitorPriv(env.priv().data(), E, mpriv_.data());
    mpriv = mpriv_.data();
  }
  policy_->NextModes(obs_.data(), actions, mpriv, modes_.data(), E, next_modes);
}

}  // namespace lemca::rl
