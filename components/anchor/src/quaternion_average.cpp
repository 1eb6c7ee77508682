#include "canopy/anchor/quaternion_average.hpp"

#include <cmath>
#include <stdexcept>

namespace canopy::anchor {

Eigen::Quaterniond average_rotation(std::span<const Eigen::Quaterniond> rotations,
                                    std::span<const double> weights) {
  if (rotations.empty() || rotations.size() != weights.size())
    throw std::invalid_argument("average_rotation: needs one weight per rotation, and at least one rotation");
  const Eigen::Vector4d first = rotations[0].coeffs();
  Eigen::Vector4d v = Eigen::Vector4d::Zero();
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Eigen::Vector4d q = rotations[i].coeffs();
    v += (q.dot(first) < 0 ? -weights[i] : weights[i]) * q;
  }
  const double norm2 = v.squaredNorm();
  v = norm2 > 1e-18 ? Eigen::Vector4d(v / std::sqrt(norm2)) : first;
  // Power iteration with M v = Σ w_i q_i (q_iᵀ v), without forming M.
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Vector4d next = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < rotations.size(); ++i) {
      const Eigen::Vector4d q = rotations[i].coeffs();
      next += (weights[i] * q.dot(v)) * q;
    }
    next /= std::sqrt(next.squaredNorm());
    const double change = (next - v).squaredNorm();
    v = next;
    // |Δq| < 1e-9: the step after is ~1e-9 × (λ₂/λ₁) closer still, nanoradians a
    // reference orientation has no use for (one step fewer than 1e-11 for nearby ones).
    if (change < 1e-18) break;
  }
  return Eigen::Quaterniond(v.w(), v.x(), v.y(), v.z());  // coeffs() is x, y, z, w
}

}  // namespace canopy::anchor
