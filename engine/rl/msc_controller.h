// The MSC-PPO policy as a Controller (engine/sim/controller.h): deterministic actions
// a = tanh(mean) of each env's mode actor on its normalised observation, and, with monitors,
// σ_{t+1} = argmax λ_σt(o_t, a_t). Without monitors (stage-I weights, the oracle, one-mode
// designs) the engine's privileged δ switches modes. Stateless per environment.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/rl/policy.h"
#include "engine/sim/controller.h"

namespace lemca::rl {

class MscController : public Controller {
 public:
  // Acts with `policy`, which must outlive the controller (the trainer's live policy).
  MscController(const MscPolicy& policy, bool monitors);
  // Owns the policy (one loaded from a checkpoint).
  MscController(std::unique_ptr<MscPolicy> policy, bool monitors);

  void Reset(const BatchEnv& env, const uint8_t* mask) override {}
  void Act(const BatchEnv& env, float* actions, int32_t* next_modes) override;
  bool switches_modes() const override { return monitors_; }

  const MscPolicy& policy() const { return *policy_; }

 private:
  std::unique_ptr<MscPolicy> owned_;
  const MscPolicy* policy_;
  bool monitors_;               // learned monitors switch modes (a multi-mode policy with monitors)
  std::vector<float> obs_;      // (E, D) normalised observations
  std::vector<float> mpriv_;    // (E, P) privileged monitor inputs
  std::vector<int32_t> modes_;  // (E)
};

}  // namespace lemca::rl
