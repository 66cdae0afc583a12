#pragma once
// SE(3) pose-graph optimisation with Ceres (the keyframe back end): relative-pose edges with
// information matrices, optional robust loss, gravity priors on roll/pitch. Incremental: add
// nodes and edges, optimise, add more, optimise again (the Ceres problem is kept).
//
// Cost: see pose_graph.cpp's header comment (measured numbers for 100 and 1000 nodes).

#include <deque>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "core/geometry.hpp"

namespace ceres {
class Problem;
class Manifold;
class ResidualBlock;
}  // namespace ceres

namespace morphnav::slam {

class PoseGraph {
 public:
  enum class RobustLoss { kCauchy, kHuber };
  struct Options {
    RobustLoss robust_loss = RobustLoss::kCauchy;
    /// Scale of the robust loss on the whitened residual (1 = one standard deviation).
    double robust_scale = 1.0;
    int num_threads = 1;
  };

  PoseGraph();
  explicit PoseGraph(const Options& options);
  ~PoseGraph();
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  /// Adds a node (pose of the node frame in the map); returns its index 0, 1, ...
  int addNode(const core::Pose3& initial);
  void setFixed(int node, bool fixed = true);

  /// Measurement of node `to` in the frame of node `from` (T_from^-1 T_to) with a 6x6
  /// information matrix in the tangent order (translation x, y, z, rotation x, y, z; the
  /// rotation error is 2 vec(q_err) ~ the small angle). `robust` applies the loss of Options.
  /// Returns the edge index 0, 1, ... (used by outlierEdges). Throws std::invalid_argument
  /// on unknown nodes, from == to, or an information matrix that is not symmetric PSD.
  int addEdge(int from, int to, const core::Pose3& relative,
              const Eigen::Matrix<double, 6, 6>& information, bool robust);

  /// The node frame's measured "up" direction (unit, in the node frame; e.g. the
  /// accelerometer's gravity reaction rotated into it) should map to map +z, with standard
  /// deviation sigma_rad: constrains roll/pitch, not yaw.
  void addGravityPrior(int node, const core::Vec3& up_in_node, double sigma_rad);

  struct Summary {
    bool converged = false;
    int iterations = 0;
    double initial_cost = 0.0;
    double final_cost = 0.0;
  };
  /// Levenberg-Marquardt from the current poses. If no node is fixed, node 0 is held for this
  /// solve (the gauge) so the graph does not drift as a whole: its whole pose, or only its
  /// position and its heading (yaw) once the graph has gravity priors (so that it can level).
  Summary optimize(int max_iterations = 50);

  core::Pose3 pose(int node) const;
  int size() const { return static_cast<int>(nodes_.size()); }
  int edgeCount() const { return static_cast<int>(edges_.size()); }

  /// Whitened squared residual r^T r of an edge at the current poses (before the robust
  /// loss): chi-square distributed with 6 dof for a correct edge.
  double edgeChi2(int edge) const;
  /// Edges (robust or not) whose chi2 exceeds `chi2_threshold` (e.g. 12.59 = 95 % for 6 dof).
  std::vector<int> outlierEdges(double chi2_threshold) const;

 private:
  struct Node {
    double p[3];
    double q[4];  // Eigen order x, y, z, w
    bool fixed = false;
  };
  struct Edge {
    int from, to;
    core::Pose3 relative;
    Eigen::Matrix<double, 6, 6> sqrt_information;
  };
  void checkNode(int node, const char* what) const;

  Options options_;
  std::deque<Node> nodes_;  // deque: parameter block addresses stay valid as nodes are added
  std::vector<Edge> edges_;
  int gravity_priors_ = 0;
  std::unique_ptr<ceres::Problem> problem_;
  ceres::Manifold* quaternion_manifold_ = nullptr;  // owned by problem_
};

}  // namespace morphnav::slam
