// The estimator's frontend: grid-bucketed ORB keypoints in the left image, stereo
// matches along the rectified rows of the right image (descriptor distance, epipolar and
// disparity checks) and their triangulation; and matching of predicted landmark
// projections to keypoints (temporal matching, guided by the IMU-predicted pose).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace canopy::estimator::vio {

// A view of an 8-bit grey image (not owned).
struct GrayImage {
  int width = 0, height = 0, stride = 0;
  const std::uint8_t* data = nullptr;
};

// A rectified pinhole stereo pair: camera 2 sits baseline_m along camera 1's x axis.
struct StereoCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0, baseline_m = 0;
  int width = 0, height = 0;
  bool IsValid(std::string* error) const;
  Eigen::Vector2d project(const Eigen::Vector3d& point_C1) const;
  bool in_image(const Eigen::Vector2d& uv, double border_px = 0) const;
};

using Descriptor = std::array<std::uint8_t, 32>;  // ORB, 256 bits
int hamming_distance(const Descriptor& a, const Descriptor& b);

struct Keypoint {
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();  // left image [px]
  float response = 0;
  int octave = 0;
  Descriptor descriptor{};
  double right_u = -1;  // the stereo match's column in the right image; < 0: none
  bool corner = true;   // else an edge (FrontendOptions::min_corner_ratio): not tracked
  bool has_stereo() const { return right_u >= 0; }
};

struct FrontendOptions {
  int grid_cols = 8, grid_rows = 6;  // detection buckets
  int max_keypoints = 1000;          // spread evenly over the buckets
  int fast_threshold = 10;
  // 0: by image size — 3 from 480 px wide, else 1 (ORB's 31 px patches and 19 px borders
  // leave too little of a small image's coarse levels; on the 320×240 simulator frames
  // one level drifts less than half as much as three).
  int pyramid_levels = 0;
  int levels_for(int image_width) const {
    return pyramid_levels > 0 ? pyramid_levels : image_width >= 480 ? 3 : 1;
  }
  // A keypoint whose gradient structure tensor has a smaller/larger eigenvalue ratio
  // than this is an edge (bark streaks, trunk silhouettes), not a corner: its place along
  // the edge is undetermined, and tracks of such keypoints slid along them and biased the
  // height of forest flights. Edges fill a grid cell's quota after its corners, for place
  // recognition, but are not tracked. 0: every keypoint is a corner.
  double min_corner_ratio = 0.25;
  double stereo_max_row_error_px = 2.0;  // epipolar check on rectified rows
  double stereo_min_disparity_px = 0.5;  // farthest point: f·b / d
  double stereo_max_disparity_px = 120;  // nearest point
  int max_hamming = 50;                  // descriptor match threshold
  double ratio = 0.9;                    // best / second best distance
  bool IsValid(std::string* error) const;
};

struct FrameFeatures {
  std::vector<Keypoint> keypoints;
  int stereo_matches = 0;
};

class StereoFrontend {
 public:
  StereoFrontend(const FrontendOptions& options, const StereoCamera& camera);
  ~StereoFrontend();
  StereoFrontend(const StereoFrontend&) = delete;
  StereoFrontend& operator=(const StereoFrontend&) = delete;

  // Keypoints of the left image with their stereo matches. Images must have the camera's size.
  FrameFeatures detect(const GrayImage& left, const GrayImage& right) const;
  // Keypoints and descriptors of one image, bucketed (the right image uses it too).
  std::vector<Keypoint> detect_keypoints(const GrayImage& image) const;
  // Matches left keypoints to right keypoints along rows; sets right_u. Returns the count.
  int match_stereo(std::vector<Keypoint>& left, const std::vector<Keypoint>& right) const;
  // Refines each stereo match to sub-pixel disparity by patch correlation along the row;
  // drops matches whose correlation has no clear minimum.
  void refine_stereo(const GrayImage& left, const GrayImage& right, std::vector<Keypoint>& keypoints) const;

  const StereoCamera& camera() const { return camera_; }
  const FrontendOptions& options() const { return options_; }

 private:
  struct Detector;
  FrontendOptions options_;
  StereoCamera camera_;
  std::unique_ptr<Detector> detector_;
};

// The point in camera 1 from a rectified stereo match (u_right < u_left).
Eigen::Vector3d triangulate(const StereoCamera& camera, const Eigen::Vector2d& uv_left, double u_right);

// A landmark's predicted position in the new image, with its descriptor.
struct ProjectedLandmark {
  Eigen::Vector2d uv;
  Descriptor descriptor;
};

// For each landmark, the keypoint (index) it matches within radius_px, or -1; a keypoint
// goes to at most one landmark (the closest in descriptor distance).
std::vector<int> match_projections(const std::vector<ProjectedLandmark>& landmarks,
                                   const std::vector<Keypoint>& keypoints, double radius_px, int max_hamming,
                                   double ratio);

}  // namespace canopy::estimator::vio
