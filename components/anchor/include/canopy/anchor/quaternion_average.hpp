// Weighted average of rotations (Markley et al. 2007, "Averaging Quaternions"): the
// unit eigenvector of M = Σ w_i q_i q_iᵀ with the largest eigenvalue, which does not
// depend on the sign of any q_i. Found by power iteration from the sign-aligned
// weighted mean: for nearby rotations (the anchoring case) it converges in two or
// three steps, and it never needs a general eigen-decomposition.
#pragma once

#include <Eigen/Geometry>
#include <span>

namespace canopy::anchor {

// `weights` ≥ 0, not all zero, one per quaternion (unit quaternions).
Eigen::Quaterniond average_rotation(std::span<const Eigen::Quaterniond> rotations,
                                    std::span<const double> weights);

}  // namespace canopy::anchor
