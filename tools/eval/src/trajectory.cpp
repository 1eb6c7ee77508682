#include "canopy/eval/trajectory.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace canopy::eval {

namespace {

[[noreturn]] void malformed(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<double> numbers(const std::string& text) {
  std::string s = text;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::vector<double> values;
  double v;
  while (in >> v) values.push_back(v);
  return values;
}

}  // namespace

Format parse_format(const std::string& name) {
  if (name == "tum") return Format::tum;
  if (name == "euroc") return Format::euroc;
  if (name == "kitti") return Format::kitti;
  throw std::invalid_argument("unknown trajectory format '" + name + "' (tum, euroc or kitti)");
}

Alignment parse_alignment(const std::string& name) {
  if (name == "none") return Alignment::none;
  if (name == "se3") return Alignment::se3;
  if (name == "sim3") return Alignment::sim3;
  throw std::invalid_argument("unknown alignment '" + name + "' (none, se3 or sim3)");
}

Trajectory read_trajectory(const std::string& path, Format format) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot read trajectory '" + path + "'");
  Trajectory t;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<double> v = numbers(line);
    switch (format) {
      case Format::tum:
        if (v.size() != 8)
          malformed(path, number,
                    "TUM needs 8 numbers (t x y z qx qy qz qw), got " + std::to_string(v.size()));
        t.stamps.push_back(v[0]);
        t.positions.emplace_back(v[1], v[2], v[3]);
        t.orientations.emplace_back(v[7], v[4], v[5], v[6]);
        break;
      case Format::euroc:
        if (v.size() < 8)
          malformed(
              path, number,
              "EuRoC needs ns, px, py, pz, qw, qx, qy, qz, got " + std::to_string(v.size()) + " numbers");
        t.stamps.push_back(v[0] * 1e-9);
        t.positions.emplace_back(v[1], v[2], v[3]);
        t.orientations.emplace_back(v[4], v[5], v[6], v[7]);
        break;
      case Format::kitti: {
        if (v.size() != 12)
          malformed(path, number,
                    "KITTI needs 12 numbers (3 × 4 row-major), got " + std::to_string(v.size()));
        Eigen::Matrix3d r;
        r << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
        t.stamps.push_back(static_cast<double>(t.positions.size()));
        t.positions.emplace_back(v[3], v[7], v[11]);
        t.orientations.emplace_back(r);
        break;
      }
    }
    if (!t.positions.back().allFinite()) malformed(path, number, "non-finite position");
  }
  return t;
}

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& a, const Trajectory& b,
                                                           double max_dt) {
  const bool a_shorter = a.size() <= b.size();
  const Trajectory& shorter = a_shorter ? a : b;
  const Trajectory& longer = a_shorter ? b : a;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const double t = shorter.stamps[i];
    const auto it = std::lower_bound(longer.stamps.begin(), longer.stamps.end(), t);
    std::size_t best = longer.size();
    double best_dt = INFINITY;
    for (auto candidate : {it, it == longer.stamps.begin() ? it : it - 1}) {
      if (candidate == longer.stamps.end()) continue;
      const double dt = std::abs(*candidate - t);
      if (dt < best_dt) {
        best_dt = dt;
        best = static_cast<std::size_t>(candidate - longer.stamps.begin());
      }
    }
    if (best < longer.size() && best_dt <= max_dt)
      pairs.emplace_back(a_shorter ? i : best, a_shorter ? best : i);
  }
  return pairs;
}

Similarity umeyama(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& ref,
                   bool with_scale) {
  const std::size_t n = est.size();
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_ref = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    mean_est += est[i];
    mean_ref += ref[i];
  }
  mean_est /= static_cast<double>(n);
  mean_ref /= static_cast<double>(n);
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double variance_est = 0;
  for (std::size_t i = 0; i < n; ++i) {
    covariance += (ref[i] - mean_ref) * (est[i] - mean_est).transpose();
    variance_est += (est[i] - mean_est).squaredNorm();
  }
  covariance /= static_cast<double>(n);
  variance_est /= static_cast<double>(n);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0)
    s(2, 2) = -1;  // a rotation, not a reflection
  Similarity out;
  out.rotation = svd.matrixU() * s * svd.matrixV().transpose();
  out.scale = with_scale ? (svd.singularValues().asDiagonal() * s).trace() / variance_est : 1.0;
  out.translation = mean_ref - out.scale * out.rotation * mean_est;
  return out;
}

ErrorStatistics absolute_position_error(const Trajectory& ref, const Trajectory& est, Alignment alignment,
                                        double max_dt) {
  const auto pairs = associate(ref, est, max_dt);
  if (pairs.size() < 3)
    throw std::invalid_argument("only " + std::to_string(pairs.size()) + " poses associate within " +
                                std::to_string(max_dt) + " s (need 3)");
  std::vector<Eigen::Vector3d> r, e;
  for (const auto& [i, j] : pairs) {
    r.push_back(ref.positions[i]);
    e.push_back(est.positions[j]);
  }
  const Similarity align =
      alignment == Alignment::none ? Similarity{} : umeyama(e, r, alignment == Alignment::sim3);
  std::vector<double> errors;
  double sum = 0, sum_sq = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    const double d = (r[k] - align(e[k])).norm();
    errors.push_back(d);
    sum += d;
    sum_sq += d * d;
  }
  ErrorStatistics s;
  s.n = errors.size();
  s.rmse = std::sqrt(sum_sq / s.n);
  s.mean = sum / s.n;
  s.max = *std::max_element(errors.begin(), errors.end());
  std::sort(errors.begin(), errors.end());
  s.median = s.n % 2 == 1 ? errors[s.n / 2] : 0.5 * (errors[s.n / 2 - 1] + errors[s.n / 2]);
  return s;
}

}  // namespace canopy::eval
