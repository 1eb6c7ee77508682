#include "canopy/estimator/slam/loop_correction.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

bool LoopCorrectionOptions::IsValid(std::string* error) const {
  if (!(max_drift_fraction >= 0))
    return invalid(error, "LoopCorrectionOptions: max_drift_fraction must be >= 0, got ", max_drift_fraction);
  if (!(min_position_m >= 0))
    return invalid(error, "LoopCorrectionOptions: min_position_m must be >= 0, got ", min_position_m);
  if (!(max_rotation_deg_per_m >= 0))
    return invalid(error, "LoopCorrectionOptions: max_rotation_deg_per_m must be >= 0, got ",
                   max_rotation_deg_per_m);
  if (!(min_rotation_deg >= 0))
    return invalid(error, "LoopCorrectionOptions: min_rotation_deg must be >= 0, got ", min_rotation_deg);
  return true;
}

LoopCorrection correct_loop(const std::vector<Eigen::Isometry3d>& chain,
                            const Eigen::Isometry3d& T_WS_current, const LoopCorrectionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  if (chain.size() < 2)
    throw std::invalid_argument("correct_loop: the chain needs the revisited and the current state");
  LoopCorrection c;
  const std::size_t n = chain.size() - 1;
  std::vector<double> travelled(chain.size(), 0.0);
  for (std::size_t k = 1; k <= n; ++k)
    travelled[k] = travelled[k - 1] + (chain[k].translation() - chain[k - 1].translation()).norm();
  c.distance_m = travelled[n];
  // Yaw and position only: roll and pitch are not the loop's to correct (see the header).
  const Eigen::Vector3d rotation_error(
      0, 0, std::remainder(vio::yaw_of(T_WS_current.linear()) - vio::yaw_of(chain[n].linear()), 2 * M_PI));
  Eigen::Isometry3d target = chain[n];
  target.linear() = vio::exp_so3(rotation_error) * chain[n].linear();
  target.translation() = T_WS_current.translation();
  c.position_error_m = (target.translation() - chain[n].translation()).norm();
  c.rotation_error_deg = rotation_error.norm() * 180 / M_PI;
  const double position_budget = options.position_budget_m(c.distance_m);
  const double rotation_budget = options.rotation_budget_deg(c.distance_m);
  if (c.position_error_m > position_budget || c.rotation_error_deg > rotation_budget) {
    std::ostringstream why;
    why << "the loop's error (" << c.position_error_m << " m, " << c.rotation_error_deg << " deg after "
        << c.distance_m << " m) exceeds the drift budget (" << position_budget << " m, " << rotation_budget
        << " deg)";
    c.refusal = why.str();
    return c;
  }
  // The rotation by state index; each step of the path turned by its state's share.
  c.chain = chain;
  for (std::size_t k = 1; k <= n; ++k) {
    const Eigen::Matrix3d turn = vio::exp_so3(rotation_error * (double(k) / double(n)));
    c.chain[k].linear() = turn * chain[k].linear();
    c.chain[k].translation() =
        c.chain[k - 1].translation() + turn * (chain[k].translation() - chain[k - 1].translation());
  }
  // What is left of the position error, by distance travelled (by index on a chain that
  // did not move).
  const Eigen::Vector3d rest = target.translation() - c.chain[n].translation();
  for (std::size_t k = 1; k <= n; ++k) {
    const double share = c.distance_m > 0 ? travelled[k] / c.distance_m : double(k) / double(n);
    c.chain[k].translation() += share * rest;
  }
  c.chain[n] = target;  // exactly, not up to rounding
  c.accepted = true;
  return c;
}

}  // namespace canopy::estimator::slam
