#include "canopy/estimator/vio/stereo_frontend.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/features2d.hpp>

#include "canopy/fields.hpp"

namespace canopy::estimator::vio {

bool StereoCamera::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, parts...); };
  if (!(fx > 0 && fy > 0)) return fail("focal lengths fx, fy must be > 0, got ", fx, " and ", fy);
  if (!(baseline_m > 0))
    return fail("stereo baseline must be > 0 (camera 2 to the right of camera 1), got ", baseline_m);
  if (width < 16 || height < 16) return fail("image size must be at least 16×16, got ", width, "×", height);
  if (!(cx >= 0 && cx < width && cy >= 0 && cy < height))
    return fail("principal point must lie in the image, got (", cx, ", ", cy, ") in ", width, "×", height);
  return true;
}

Eigen::Vector2d StereoCamera::project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

bool StereoCamera::in_image(const Eigen::Vector2d& uv, double border_px) const {
  return uv.x() >= border_px && uv.y() >= border_px && uv.x() < width - border_px &&
         uv.y() < height - border_px;
}

int hamming_distance(const Descriptor& a, const Descriptor& b) {
  int distance = 0;
  for (std::size_t k = 0; k < a.size(); k += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a.data() + k, 8);
    std::memcpy(&y, b.data() + k, 8);
    distance += std::popcount(x ^ y);
  }
  return distance;
}

bool FrontendOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, parts...); };
  if (grid_cols < 1 || grid_rows < 1)
    return fail("grid_cols and grid_rows must be >= 1, got ", grid_cols, " and ", grid_rows);
  if (max_keypoints < grid_cols * grid_rows)
    return fail("max_keypoints must be at least one per grid cell (", grid_cols * grid_rows, "), got ",
                max_keypoints);
  if (fast_threshold < 1 || fast_threshold > 255)
    return fail("fast_threshold must be in [1, 255], got ", fast_threshold);
  if (pyramid_levels < 0 || pyramid_levels > 8)
    return fail("pyramid_levels must be in [0 (by image size), 8], got ", pyramid_levels);
  if (!(min_corner_ratio >= 0 && min_corner_ratio <= 1))
    return fail("min_corner_ratio must be in [0, 1], got ", min_corner_ratio);
  if (!(stereo_max_row_error_px > 0))
    return fail("stereo_max_row_error_px must be > 0, got ", stereo_max_row_error_px);
  if (!(stereo_min_disparity_px > 0 && stereo_max_disparity_px > stereo_min_disparity_px))
    return fail("stereo disparities must satisfy 0 < min < max, got ", stereo_min_disparity_px, " and ",
                stereo_max_disparity_px);
  if (max_hamming < 1 || max_hamming > 256) return fail("max_hamming must be in [1, 256], got ", max_hamming);
  if (!(ratio > 0 && ratio <= 1)) return fail("ratio must be in (0, 1], got ", ratio);
  return true;
}

struct StereoFrontend::Detector {
  cv::Ptr<cv::ORB> orb;
};

StereoFrontend::StereoFrontend(const FrontendOptions& options, const StereoCamera& camera)
    : options_(options), camera_(camera), detector_(std::make_unique<Detector>()) {
  // More candidates than kept: the buckets then choose the strongest of each cell.
  detector_->orb = cv::ORB::create(options.max_keypoints * 4, 1.2f, options.levels_for(camera.width), 19, 0,
                                   2, cv::ORB::FAST_SCORE, 31, options.fast_threshold);
}

StereoFrontend::~StereoFrontend() = default;

namespace {

// Smaller over larger eigenvalue of the gradient structure tensor around `k`, over a
// window growing with its pyramid scale: 1 for an isotropic corner, 0 for a straight edge.
double corner_ratio(const GrayImage& image, const cv::KeyPoint& k) {
  const int radius = std::max(3, static_cast<int>(std::lround(3 * k.size / 31.0)));
  const int u = static_cast<int>(std::lround(k.pt.x)), v = static_cast<int>(std::lround(k.pt.y));
  double xx = 0, xy = 0, yy = 0;
  for (int y = std::max(1, v - radius); y <= std::min(image.height - 2, v + radius); ++y) {
    const std::uint8_t* row = image.data + static_cast<std::ptrdiff_t>(y) * image.stride;
    for (int x = std::max(1, u - radius); x <= std::min(image.width - 2, u + radius); ++x) {
      const double gx = int(row[x + 1]) - int(row[x - 1]);
      const double gy = int(row[x + image.stride]) - int(row[x - image.stride]);
      xx += gx * gx;
      xy += gx * gy;
      yy += gy * gy;
    }
  }
  const double half_trace = 0.5 * (xx + yy);
  const double spread = std::sqrt(std::max(0.0, half_trace * half_trace - (xx * yy - xy * xy)));
  return half_trace > 0 ? (half_trace - spread) / (half_trace + spread) : 0.0;
}

}  // namespace

std::vector<Keypoint> StereoFrontend::detect_keypoints(const GrayImage& image) const {
  const cv::Mat mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.data),
                    static_cast<std::size_t>(image.stride));
  std::vector<cv::KeyPoint> candidates;
  detector_->orb->detect(mat, candidates);
  constexpr int kCorner = 1, kEdge = 0;  // in class_id, which description keeps
  for (auto& k : candidates) {
    k.class_id = options_.min_corner_ratio == 0 || corner_ratio(image, k) >= options_.min_corner_ratio
                     ? kCorner
                     : kEdge;
  }

  // Keep the strongest of each grid cell so features cover the image (well-conditioned
  // poses), not only its most textured part: corners first, edges to fill the cell (place
  // recognition describes the whole view with them).
  const int cells = options_.grid_cols * options_.grid_rows;
  const int per_cell = std::max(1, options_.max_keypoints / cells);
  std::vector<std::vector<cv::KeyPoint>> buckets(cells);
  for (const auto& k : candidates) {
    const int col =
        std::clamp(static_cast<int>(k.pt.x * options_.grid_cols / image.width), 0, options_.grid_cols - 1);
    const int row =
        std::clamp(static_cast<int>(k.pt.y * options_.grid_rows / image.height), 0, options_.grid_rows - 1);
    buckets[row * options_.grid_cols + col].push_back(k);
  }
  std::vector<cv::KeyPoint> kept;
  for (auto& bucket : buckets) {
    const auto end = bucket.begin() + std::min<std::ptrdiff_t>(per_cell, bucket.size());
    std::partial_sort(bucket.begin(), end, bucket.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      return a.class_id != b.class_id ? a.class_id > b.class_id : a.response > b.response;
    });
    kept.insert(kept.end(), bucket.begin(), end);
  }
  cv::Mat descriptors;
  detector_->orb->compute(mat, kept, descriptors);  // drops keypoints it cannot describe

  std::vector<Keypoint> out(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    out[i].uv = Eigen::Vector2d(kept[i].pt.x, kept[i].pt.y);
    out[i].response = kept[i].response;
    out[i].octave = kept[i].octave;
    out[i].corner = kept[i].class_id == kCorner;
    std::memcpy(out[i].descriptor.data(), descriptors.ptr(static_cast<int>(i)), out[i].descriptor.size());
  }
  return out;
}

int StereoFrontend::match_stereo(std::vector<Keypoint>& left, const std::vector<Keypoint>& right) const {
  // Right keypoints sorted by row, so each left keypoint scans only its epipolar band.
  std::vector<int> order(right.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return right[a].uv.y() < right[b].uv.y(); });
  std::vector<double> rows(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) rows[i] = right[order[i]].uv.y();

  // Best left keypoint per right keypoint, to keep the matching one-to-one.
  std::vector<int> owner(right.size(), -1), owner_distance(right.size(), std::numeric_limits<int>::max());
  std::vector<int> choice(left.size(), -1);
  for (std::size_t l = 0; l < left.size(); ++l) {
    const Keypoint& k = left[l];
    auto it = std::lower_bound(rows.begin(), rows.end(), k.uv.y() - options_.stereo_max_row_error_px);
    int best = std::numeric_limits<int>::max(), second = best, best_index = -1;
    for (auto i = static_cast<std::size_t>(it - rows.begin());
         i < rows.size() && rows[i] <= k.uv.y() + options_.stereo_max_row_error_px; ++i) {
      const Keypoint& r = right[order[i]];
      const double disparity = k.uv.x() - r.uv.x();
      if (disparity < options_.stereo_min_disparity_px || disparity > options_.stereo_max_disparity_px)
        continue;
      if (std::abs(r.octave - k.octave) > 1) continue;
      const int d = hamming_distance(k.descriptor, r.descriptor);
      if (d < best) {
        second = best;
        best = d;
        best_index = order[i];
      } else if (d < second) {
        second = d;
      }
    }
    if (best_index < 0 || best > options_.max_hamming) continue;
    if (second != std::numeric_limits<int>::max() && best > options_.ratio * second) continue;
    choice[l] = best_index;
    if (best < owner_distance[best_index]) {
      owner_distance[best_index] = best;
      owner[best_index] = static_cast<int>(l);
    }
  }
  int matches = 0;
  for (std::size_t l = 0; l < left.size(); ++l) {
    if (choice[l] >= 0 && owner[choice[l]] == static_cast<int>(l)) {
      left[l].right_u = right[choice[l]].uv.x();
      ++matches;
    }
  }
  return matches;
}

namespace {

// Sum of absolute differences of (2r+1)² patches at integer centres; -1 when outside.
int patch_sad(const GrayImage& a, int ua, int va, const GrayImage& b, int ub, int vb, int r) {
  if (ua - r < 0 || va - r < 0 || ua + r >= a.width || va + r >= a.height) return -1;
  if (ub - r < 0 || vb - r < 0 || ub + r >= b.width || vb + r >= b.height) return -1;
  int sad = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const std::uint8_t* pa = a.data + static_cast<std::ptrdiff_t>(va + dy) * a.stride + ua;
    const std::uint8_t* pb = b.data + static_cast<std::ptrdiff_t>(vb + dy) * b.stride + ub;
    for (int dx = -r; dx <= r; ++dx) sad += std::abs(int(pa[dx]) - int(pb[dx]));
  }
  return sad;
}

}  // namespace

void StereoFrontend::refine_stereo(const GrayImage& left, const GrayImage& right,
                                   std::vector<Keypoint>& keypoints) const {
  // Keypoints of coarser pyramid levels sit to within a pixel or more; the disparity of a
  // distant trunk is a few pixels. Patch correlation along the row, with a parabola
  // through the best three costs, gives it to a fraction of a pixel (as ORB-SLAM does).
  constexpr int kRadius = 5, kSearch = 3;
  for (auto& k : keypoints) {
    if (!k.has_stereo()) continue;
    const int u = static_cast<int>(std::lround(k.uv.x())), v = static_cast<int>(std::lround(k.uv.y()));
    const int u_right = static_cast<int>(std::lround(k.right_u));
    std::array<int, 2 * kSearch + 1> cost{};
    int best = 0;
    bool inside = true;
    for (int i = 0; i < static_cast<int>(cost.size()) && inside; ++i) {
      cost[i] = patch_sad(left, u, v, right, u_right + i - kSearch, v, kRadius);
      inside = cost[i] >= 0;
      if (cost[i] < cost[best]) best = i;
    }
    if (!inside || best == 0 || best == 2 * kSearch) {
      k.right_u = -1;  // at the image's edge or the search's: no reliable disparity
      continue;
    }
    const double c0 = cost[best - 1], c1 = cost[best], c2 = cost[best + 1];
    const double denominator = c0 - 2 * c1 + c2;
    const double offset = denominator > 0 ? std::clamp(0.5 * (c0 - c2) / denominator, -0.5, 0.5) : 0.0;
    const double refined = u_right + (best - kSearch) + offset;
    if (u - refined < options_.stereo_min_disparity_px || u - refined > options_.stereo_max_disparity_px) {
      k.right_u = -1;
      continue;
    }
    k.uv = Eigen::Vector2d(u, v);
    k.right_u = refined;
  }
}

FrameFeatures StereoFrontend::detect(const GrayImage& left, const GrayImage& right) const {
  FrameFeatures features;
  features.keypoints = detect_keypoints(left);
  match_stereo(features.keypoints, detect_keypoints(right));
  refine_stereo(left, right, features.keypoints);
  features.stereo_matches =
      static_cast<int>(std::count_if(features.keypoints.begin(), features.keypoints.end(),
                                     [](const Keypoint& k) { return k.has_stereo(); }));
  return features;
}

Eigen::Vector3d triangulate(const StereoCamera& camera, const Eigen::Vector2d& uv_left, double u_right) {
  const double depth = camera.fx * camera.baseline_m / (uv_left.x() - u_right);
  return {(uv_left.x() - camera.cx) * depth / camera.fx, (uv_left.y() - camera.cy) * depth / camera.fy,
          depth};
}

std::vector<int> match_projections(const std::vector<ProjectedLandmark>& landmarks,
                                   const std::vector<Keypoint>& keypoints, double radius_px, int max_hamming,
                                   double ratio) {
  // Keypoints hashed into square cells of the search radius: a query visits 3×3 cells.
  const double cell = std::max(radius_px, 1.0);
  auto key = [&](const Eigen::Vector2d& uv) {
    return std::make_pair(static_cast<int>(std::floor(uv.x() / cell)),
                          static_cast<int>(std::floor(uv.y() / cell)));
  };
  std::vector<std::pair<std::pair<int, int>, int>> cells(keypoints.size());
  for (std::size_t i = 0; i < keypoints.size(); ++i) cells[i] = {key(keypoints[i].uv), static_cast<int>(i)};
  std::sort(cells.begin(), cells.end());

  std::vector<int> match(landmarks.size(), -1);
  std::vector<int> owner(keypoints.size(), -1),
      owner_distance(keypoints.size(), std::numeric_limits<int>::max());
  const double r2 = radius_px * radius_px;
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    const auto [cx, cy] = key(landmarks[l].uv);
    int best = std::numeric_limits<int>::max(), second = best, best_index = -1;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const std::pair<int, int> c{cx + dx, cy + dy};
        auto it = std::lower_bound(cells.begin(), cells.end(), std::make_pair(c, -1));
        for (; it != cells.end() && it->first == c; ++it) {
          const Keypoint& k = keypoints[it->second];
          if ((k.uv - landmarks[l].uv).squaredNorm() > r2) continue;
          const int d = hamming_distance(k.descriptor, landmarks[l].descriptor);
          if (d < best) {
            second = best;
            best = d;
            best_index = it->second;
          } else if (d < second) {
            second = d;
          }
        }
      }
    }
    if (best_index < 0 || best > max_hamming) continue;
    if (second != std::numeric_limits<int>::max() && best > ratio * second) continue;
    if (best < owner_distance[best_index]) {
      if (owner[best_index] >= 0) match[owner[best_index]] = -1;
      owner_distance[best_index] = best;
      owner[best_index] = static_cast<int>(l);
      match[l] = best_index;
    }
  }
  return match;
}

}  // namespace canopy::estimator::vio
