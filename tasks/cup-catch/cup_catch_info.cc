#include "tasks/cup-catch/cup_catch_info.h"

namespace lemca {

// 50 Hz (dm_control: 10 physics steps of 0.002 s per control step). The ball hangs on a
// 0.3 m string from the cup; the target is the point 0.05 m above the cup's bottom centre.
CupCatchInfo::CupCatchInfo()
    : RayScanTaskInfo(
          "cup-catch", 0.02,
          {
              {"ball_to_target_x", -0.4, 0.4, "target x minus ball x (m)"},
              {"ball_to_target_z", -0.4, 0.4,
               "target z minus ball z (m); positive when the ball is below the target"},
              {"ball_to_target_dist", 0.0, 0.4,
               "distance from ball to target (m); caught when |dx|, |dz| < 0.025"},
              {"cup_x", -0.5, 0.5, "cup horizontal displacement from its rest position (m)"},
              {"cup_z", -0.5, 0.5, "cup vertical displacement from its rest height 0.6 m (m)"},
              {"ball_vel_x", -5.0, 5.0, "ball horizontal velocity (m/s)"},
              {"ball_vel_z", -5.0, 5.0, "ball vertical velocity (m/s)"},
          }) {}

}  // namespace lemca
