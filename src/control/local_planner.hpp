#pragma once
// Local planner interface (Nav2's Controller): follows a global path on the costmap and returns
// a velocity command for the UGV. Free of middleware: poses in, twist out.

#include <string_view>
#include <vector>

#include "core/geometry.hpp"
#include "mapping/costmap_2d.hpp"

namespace morphnav::control {

struct Twist2 {
  double v = 0.0;  ///< forward, m/s
  double w = 0.0;  ///< yaw rate, rad/s
};

enum class LocalPlanStatus {
  kFollowing,        ///< driving along the path
  kRotatingInPlace,  ///< heading error too large: turning on the spot first
  kGoalReached,      ///< within the goal tolerance; command is zero
  kRecovering,       ///< stuck or oscillating: executing the recovery manoeuvre
  kNoValidCommand,   ///< every sampled trajectory collides; command is zero
};
std::string_view localPlanStatusName(LocalPlanStatus s);

struct LocalPlanResult {
  LocalPlanStatus status = LocalPlanStatus::kNoValidCommand;
  Twist2 cmd;
  int valid_samples = 0;
  int total_samples = 0;
  std::vector<core::Pose2> best_rollout;  ///< predicted poses of the chosen command
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  /// A new global path (world x, y), start to goal.
  virtual void setPath(const std::vector<core::Vec2>& path) = 0;
  /// One control cycle at time `now_s` from `pose` moving at `current`.
  virtual LocalPlanResult computeVelocity(const mapping::Costmap2D& map, const core::Pose2& pose,
                                          const Twist2& current, double now_s) = 0;
};

}  // namespace morphnav::control
