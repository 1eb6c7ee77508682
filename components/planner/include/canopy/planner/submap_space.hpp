// Navigable space over the submap subset P (the paper's Section III-F): a point is
// valid when the robot's ball around it is observed free in a submap of P (which one,
// where they disagree: `conflict_rule` below), checked in that submap's own frame K, so
// each submap moves with its keyframe.
//
// A segment is valid when every sample along it, spaced `check_step_m`, is valid, each
// in whichever submap of P holds it: the union is per sample, not per segment. This
// removes the weakness of "free in one single submap" (a free segment that straddles
// two submaps would be rejected) and stays safe, because each sample's whole ball is
// free in one consistent submap. Between samples the swept capsule is covered by
// checking balls of radius √(r² + (step/2)²) instead of r.
//
// Where submaps of P disagree about a ball (`conflict_rule`):
//   newest  (the default) the newest submap that observed the ball decides — free when it
//           saw the whole ball free, blocked when it saw an obstacle in it; older submaps
//           only speak where no newer one looked. Drift grows with distance travelled, so
//           the newest submap is the one built closest in time to the vehicle's current
//           estimate, and an older one of the same place is off by all the drift since.
//   vote    free only when more submaps saw the ball free than saw an obstacle in it.
//   any     the paper's rule: free in any submap of P.
// After drift, two submaps of one place disagree by the drift, and the union of their
// free space (any) opens ways through trunks — P reaches far along the covisibility
// graph, e.g. from the way back through the turn to the way out. Measured on the Table I
// mission (depth.truth, 80 m, elastic anchoring): without the vote 6 of 7 runs collided,
// 4 of them before any loop closure; with it, 6 of the same 7 completed. The vote in turn
// lets a drifted older submap block the way, or the vehicle's own position, where newer
// submaps saw free space: the start-blocked hovers of the 20-seed experiment.
//
// The vehicle's own neighbourhood (`vehicle_zone_m` around its position) is mostly
// unobserved — the camera looks forward and sits ahead of the body — yet the vehicle
// is there: in that zone only observed occupied space is avoided.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "canopy/fields.hpp"
#include "canopy/planner/free_space_grid.hpp"

namespace canopy::planner {

enum class ConflictRule { newest, vote, any };
constexpr std::array<EnumName<ConflictRule>, 3> enum_names(ConflictRule) {
  return {{{ConflictRule::newest, "newest"}, {ConflictRule::vote, "vote"}, {ConflictRule::any, "any"}}};
}

struct SubmapSpaceOptions {
  double robot_radius_m = 0.35;                       // the drone's collision sphere plus a margin
  double check_step_m = 0.05;                         // sample spacing along segments
  double vehicle_zone_m = 1.0;                        // around the vehicle only occupied space is avoided
  ConflictRule conflict_rule = ConflictRule::newest;  // see above
  bool IsValid(std::string* error) const;
  // The ball radius the grids are built for.
  double clearance_m() const;
  template <class Visit>
  void visit_fields(Visit&& visit) {
    visit(field("robot_radius_m", robot_radius_m, "collision radius the plan keeps free [m]",
                Bounds::range(0.01, 5)));
    visit(
        field("check_step_m", check_step_m, "sample spacing of segment checks [m]", Bounds::range(0.005, 1)));
    visit(field("vehicle_zone_m", vehicle_zone_m,
                "around the vehicle only observed occupied space is avoided [m]", Bounds::range(0, 5)));
    visit(field("conflict_rule", conflict_rule,
                "where submaps of P disagree: the newest that observed the ball decides (newest), free in "
                "more than saw an obstacle (vote), free in any (any, the paper's)"));
  }
};

struct Box {
  Eigen::Vector3d min, max;
};

class SubmapSpace {
 public:
  explicit SubmapSpace(const SubmapSpaceOptions& options);

  // A submap's content; rebuilt only when (id, version) is new. Throws
  // std::invalid_argument when the octree does not parse.
  void set_submap(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
                  const Eigen::Isometry3d& T_WK, std::string_view octomap_binary, double resolution_m);
  // Dense voxels from elsewhere (tests, tools).
  void set_submap(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
                  const Eigen::Isometry3d& T_WK, const FreeSpaceGrid::DenseVoxels& voxels);
  bool has(std::uint64_t id, std::uint32_t version) const;
  // Whether the submap moved (unknown ids are ignored: false).
  bool set_pose(std::uint64_t id, const Eigen::Isometry3d& T_WK);
  // The subset P (ids); all submaps when never called.
  void select(const std::vector<std::uint64_t>& ids);
  const std::vector<std::uint64_t>& selected() const { return selected_; }
  // Submap id → anchor keyframe id, of every submap held.
  std::map<std::uint64_t, std::uint64_t> anchors() const;
  void set_vehicle(const Eigen::Vector3d& p_W) { vehicle_W_ = p_W; }

  bool point_valid(const Eigen::Vector3d& p_W) const;
  // The newest submap of P that observed the ball around p saw an obstacle in it (a
  // ball partly unobserved and obstacle-free in every submap is not blocked).
  bool seen_blocked(const Eigen::Vector3d& p_W) const { return newest_observation(p_W) == false; }
  bool segment_valid(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  // The last valid fraction of the segment (0..1) and whether all of it is valid.
  bool segment_valid(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double* last_valid) const;
  // The valid point nearest to `from` within `radius` (on a lattice of 0.1 m, or of
  // check_step_m when coarser) that a straight move from `from` reaches without touching
  // what the newest submap of P saw occupied (a move that starts inside its margin must
  // leave it within robot_radius_m): where to go first when the vehicle's own position
  // is blocked — by an older submap that a correction left a few decimetres off, or by a
  // trunk that tracking error brought the vehicle closer to than the margin. nullopt
  // when none is.
  std::optional<Eigen::Vector3d> escape_point(const Eigen::Vector3d& from, double radius) const;
  // Bounds of P's grids in W (each box's corners transformed); nullopt when P is empty.
  std::optional<Box> bounds() const;
  std::size_t memory_bytes() const;
  const SubmapSpaceOptions& options() const { return options_; }

 private:
  struct Entry {
    std::uint64_t anchor_state = 0;
    std::uint32_t version = 0;
    Eigen::Isometry3d T_KW = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d T_WK = Eigen::Isometry3d::Identity();
    std::shared_ptr<const FreeSpaceGrid> grid;
  };
  void store(std::uint64_t id, std::uint64_t anchor_state, std::uint32_t version,
             const Eigen::Isometry3d& T_WK, FreeSpaceGrid grid);
  bool safe_in_selected(const Eigen::Vector3d& p_W) const;
  bool unobstructed_in_selected(const Eigen::Vector3d& p_W) const;
  // More submaps of P saw the ball around p free than saw an obstacle in it.
  bool free_outvotes_obstacles(const Eigen::Vector3d& p_W) const;
  // What the newest submap of P that observed the ball around p saw: free (true),
  // an obstacle (false), or nullopt when none observed it.
  std::optional<bool> newest_observation(const Eigen::Vector3d& p_W) const;

  SubmapSpaceOptions options_;
  std::map<std::uint64_t, Entry> submaps_;
  std::vector<std::uint64_t> selected_;
  bool select_all_ = true;
  std::vector<const Entry*> active_;  // the entries of P, newest (highest id) first
  Eigen::Vector3d vehicle_W_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  void refresh_active();
};

}  // namespace canopy::planner
