#include "tasks/cartpole-swingup/cartpole_swingup_info.h"

#include <numbers>

namespace lemca {

// 100 Hz (dm_control: physics step 0.01 s, one physics step per control step).
CartpoleSwingupInfo::CartpoleSwingupInfo()
    : RayScanTaskInfo(
          "cartpole-swingup", 0.01,
          {
              {"cart_pos", -1.8, 1.8, "cart position on the rail (m); the rail ends at +-1.8"},
              {"cart_vel", -5.0, 5.0, "cart velocity (m/s)"},
              {"pole_angle", -std::numbers::pi, std::numbers::pi,
               "pole angle from upright (rad), wrapped to [-pi, pi]; 0 = upright, +-pi = "
               "hanging down (the swing-up start)"},
              {"pole_angvel", -15.0, 15.0, "pole angular velocity (rad/s)"},
          }) {}

}  // namespace lemca
