#include "tasks/finger-spin/finger_spin_info.h"

#include <numbers>

namespace lemca {
namespace {

constexpr double kJointLimit = 110.0 * std::numbers::pi / 180.0;  // rad, both finger joints

}  // namespace

// 50 Hz (dm_control: 2 physics steps of 0.01 s per control step). The reward needs the
// spinner turning at hinge_angvel <= -15 rad/s.
FingerSpinInfo::FingerSpinInfo()
    : RayScanTaskInfo(
          "finger-spin", 0.02,
          {
              {"hinge_angle", -std::numbers::pi, std::numbers::pi,
               "spinner hinge angle (rad), wrapped to [-pi, pi]"},
              {"hinge_angvel", -30.0, 30.0,
               "spinner angular velocity (rad/s); the target is <= -15"},
              {"tip_to_spinner_dist", 0.0, 0.8,
               "distance from the fingertip to the spinner's hinge axis in the x-z plane (m)"},
              {"proximal", -kJointLimit, kJointLimit, "proximal finger joint angle (rad)"},
              {"distal", -kJointLimit, kJointLimit, "distal finger joint angle (rad)"},
          }) {}

}  // namespace lemca
