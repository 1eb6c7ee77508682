#include "canopy/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace canopy::sim {

World::World(Forest forest, double cell_size_m)
    : forest_(std::move(forest)), cell_size_(cell_size_m), origin_(-forest_.options.size_m / 2 - 1.0) {
  n_ = static_cast<int>(std::ceil((forest_.options.size_m + 2.0) / cell_size_));
  for (const auto& t : forest_.trees) tallest_ = std::max(tallest_, t.height);
  cells_.resize(static_cast<std::size_t>(n_) * n_);
  for (int i = 0; i < static_cast<int>(forest_.trees.size()); ++i) {
    const Tree& t = forest_.trees[static_cast<std::size_t>(i)];
    const int x0 = std::clamp(static_cast<int>((t.x - t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int x1 = std::clamp(static_cast<int>((t.x + t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int y0 = std::clamp(static_cast<int>((t.y - t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int y1 = std::clamp(static_cast<int>((t.y + t.radius - origin_) / cell_size_), 0, n_ - 1);
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) cells_[static_cast<std::size_t>(cy) * n_ + cx].push_back(i);
    }
  }
}

namespace {

// Smallest t > 0 where origin + t·d meets the vertical cylinder's side within its height.
std::optional<double> hit_trunk(const Tree& t, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double ox = o.x() - t.x, oy = o.y() - t.y;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-18) return std::nullopt;  // vertical ray: parallel to the side
  const double b = 2 * (ox * d.x() + oy * d.y());
  const double c = ox * ox + oy * oy - t.radius * t.radius;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double sq = std::sqrt(disc);
  for (const double s : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
    if (s <= 1e-9) continue;
    const double z = o.z() + s * d.z();
    if (z >= 0 && z <= t.height) return s;
  }
  return std::nullopt;
}

}  // namespace

std::optional<RayHit> World::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                  double max_range) const {
  double best = max_range;
  // A rising ray leaves the layer of trunks at the tallest top: nothing beyond.
  if (d.z() > 0 && o.z() < tallest_) best = std::min(best, (tallest_ - o.z()) / d.z());
  const double limit = best;
  std::optional<RayHit> hit;
  if (d.z() < 0 && o.z() > 0) {
    const double t = -o.z() / d.z();
    if (t <= limit) {
      best = t;
      hit = RayHit{t, o + t * d, Surface::ground, -1};
    }
  }
  // Walk the grid cells the ray's xy projection crosses, nearest first.
  double gx = (o.x() - origin_) / cell_size_, gy = (o.y() - origin_) / cell_size_;
  int cx = static_cast<int>(std::floor(gx)), cy = static_cast<int>(std::floor(gy));
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dt_x = d.x() != 0 ? cell_size_ / std::abs(d.x()) : inf;
  const double dt_y = d.y() != 0 ? cell_size_ / std::abs(d.y()) : inf;
  double t_x = d.x() != 0 ? ((step_x > 0 ? (cx + 1 - gx) : (gx - cx)) * cell_size_) / std::abs(d.x()) : inf;
  double t_y = d.y() != 0 ? ((step_y > 0 ? (cy + 1 - gy) : (gy - cy)) * cell_size_) / std::abs(d.y()) : inf;
  double t_entry = 0;
  while (t_entry <= best) {
    if (cx >= 0 && cy >= 0 && cx < n_ && cy < n_) {
      for (const int i : cell(cx, cy)) {
        if (const auto s = hit_trunk(forest_.trees[static_cast<std::size_t>(i)], o, d); s && *s < best) {
          best = *s;
          hit = RayHit{*s, o + *s * d, Surface::trunk, i};
        }
      }
    } else if ((cx < 0 && step_x < 0) || (cy < 0 && step_y < 0) || (cx >= n_ && step_x > 0) ||
               (cy >= n_ && step_y > 0)) {
      break;  // left the forest for good
    }
    // A hit inside this cell cannot be beaten by a later cell.
    const double t_exit = std::min(t_x, t_y);
    if (hit && hit->distance <= t_exit) break;
    t_entry = t_exit;
    if (t_x < t_y) {
      t_x += dt_x;
      cx += step_x;
    } else {
      t_y += dt_y;
      cy += step_y;
    }
    if (t_entry == inf) break;
  }
  return hit;
}

std::optional<Contact> World::sphere_contact(const Eigen::Vector3d& c, double radius) const {
  if (c.z() - radius <= 0) return Contact{Surface::ground, -1};
  const int x0 = std::clamp(static_cast<int>((c.x() - radius - origin_) / cell_size_), 0, n_ - 1);
  const int x1 = std::clamp(static_cast<int>((c.x() + radius - origin_) / cell_size_), 0, n_ - 1);
  const int y0 = std::clamp(static_cast<int>((c.y() - radius - origin_) / cell_size_), 0, n_ - 1);
  const int y1 = std::clamp(static_cast<int>((c.y() + radius - origin_) / cell_size_), 0, n_ - 1);
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      for (const int i : cell(cx, cy)) {
        const Tree& t = forest_.trees[static_cast<std::size_t>(i)];
        // Distance from the sphere centre to the trunk (a capped segment of the axis, thickened).
        const double horizontal = std::hypot(c.x() - t.x, c.y() - t.y) - t.radius;
        const double above = c.z() - t.height;
        const double distance = above > 0 ? std::hypot(std::max(horizontal, 0.0), above) : horizontal;
        if (distance <= radius) return Contact{Surface::trunk, i};
      }
    }
  }
  return std::nullopt;
}

}  // namespace canopy::sim
