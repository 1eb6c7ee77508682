#include "canopy/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace canopy::sim {

World::World(Forest forest, double cell_size_m)
    : forest_(std::move(forest)), cell_size_(cell_size_m), origin_(-forest_.options.size_m / 2 - 1.0) {
  n_ = static_cast<int>(std::ceil((forest_.options.size_m + 2.0) / cell_size_));
  for (const auto& t : forest_.trees) tallest_ = std::max(tallest_, t.height);
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(n_) * n_);
  for (int i = 0; i < static_cast<int>(forest_.trees.size()); ++i) {
    const Tree& t = forest_.trees[static_cast<std::size_t>(i)];
    const int x0 = std::clamp(static_cast<int>((t.x - t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int x1 = std::clamp(static_cast<int>((t.x + t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int y0 = std::clamp(static_cast<int>((t.y - t.radius - origin_) / cell_size_), 0, n_ - 1);
    const int y1 = std::clamp(static_cast<int>((t.y + t.radius - origin_) / cell_size_), 0, n_ - 1);
    for (int cy = y0; cy <= y1; ++cy) {
      for (int cx = x0; cx <= x1; ++cx) cells[cell_index(cx, cy)].push_back(i);
    }
  }
  cell_begin_.reserve(cells.size() + 1);
  for (const auto& cell : cells) {
    cell_begin_.push_back(trunks_.size());
    for (const int i : cell) {
      const Tree& t = forest_.trees[static_cast<std::size_t>(i)];
      trunks_.push_back({t.x, t.y, t.radius * t.radius, t.height, i});
    }
  }
  cell_begin_.push_back(trunks_.size());
}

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
  const double a_xy = d.x() * d.x() + d.y() * d.y();
  int hit_tree = -1;
  double t_entry = 0;
  while (t_entry <= best) {
    if (cx >= 0 && cy >= 0 && cx < n_ && cy < n_) {
      const std::size_t index = cell_index(cx, cy);
      for (std::size_t k = cell_begin_[index]; k < cell_begin_[index + 1]; ++k) {
        // The side of a vertical cylinder: |o_xy + s·d_xy − c|² = r², smallest s > 0 within its height.
        const Trunk& trunk = trunks_[k];
        const double ox = o.x() - trunk.x, oy = o.y() - trunk.y;
        const double half_b = ox * d.x() + oy * d.y();
        const double c = ox * ox + oy * oy - trunk.radius_sq;
        const double disc = half_b * half_b - a_xy * c;
        if (disc < 0 || a_xy < 1e-18) continue;
        const double root = std::sqrt(disc);
        for (const double s : {(-half_b - root) / a_xy, (-half_b + root) / a_xy}) {
          if (s <= 1e-9 || s >= best) continue;
          const double z = o.z() + s * d.z();
          if (z < 0 || z > trunk.height) continue;
          best = s;
          hit_tree = trunk.tree;
          break;
        }
      }
    } else if ((cx < 0 && step_x < 0) || (cy < 0 && step_y < 0) || (cx >= n_ && step_x > 0) ||
               (cy >= n_ && step_y > 0)) {
      break;  // left the forest for good
    }
    // A hit inside this cell cannot be beaten by a later cell.
    const double t_exit = std::min(t_x, t_y);
    if (hit_tree >= 0 && best <= t_exit) break;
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
  if (hit_tree >= 0) return RayHit{best, o + best * d, Surface::trunk, hit_tree};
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
      const std::size_t index = cell_index(cx, cy);
      for (std::size_t k = cell_begin_[index]; k < cell_begin_[index + 1]; ++k) {
        const int i = trunks_[k].tree;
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
