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
  double total_weight = 0;
  for (std::size_t i = 0; i < rotations.size(); ++i) {
    const Eigen::Vector4d q = rotations[i].coeffs();
    v += (q.dot(first) < 0 ? -weights[i] : weights[i]) * q;
    total_weight += weights[i];
  }
  const double norm2 = v.squaredNorm();
  v = norm2 > 1e-18 ? Eigen::Vector4d(v / std::sqrt(norm2)) : first;
  // Power iteration with M v = Σ w_i q_i (q_iᵀ v), without forming M. Each step shrinks
  // the error by λ₂/λ₁ at most, which is bounded by ratio = (Σw − ρ) / ρ with ρ = vᵀMv
  // (λ₁ ≥ ρ, and λ₂ ≤ trace − λ₁ = Σw − λ₁), so after a step of `change` v is within
  // change · ratio / (1 − ratio) of the eigenvector. Stop when that is below 1e-10, or the
  // step itself below 1e-9: nanoradians a reference orientation has no use for. For
  // nearby rotations the ratio is tiny and this saves the step that only confirms.
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Vector4d next = Eigen::Vector4d::Zero();
    double rayleigh = 0;
    for (std::size_t i = 0; i < rotations.size(); ++i) {
      const Eigen::Vector4d q = rotations[i].coeffs();
      const double along = q.dot(v);
      next += (weights[i] * along) * q;
      rayleigh += weights[i] * along * along;
    }
    next /= std::sqrt(next.squaredNorm());
    const double change = (next - v).norm();
    v = next;
    const double ratio = (total_weight - rayleigh) / rayleigh;
    if (change < 1e-9 || (ratio < 1 && change * ratio < 1e-10 * (1 - ratio))) break;
  }
  return Eigen::Quaterniond(v.w(), v.x(), v.y(), v.z());  // coeffs() is x, y, z, w
}

}  // namespace canopy::anchor
