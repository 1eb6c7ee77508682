// A rectified stereo pair rendered by ray casting: for every pixel a ray through the
// pinhole model, the surface it meets shaded by its procedural texture, and the
// depth (z in camera 1) of camera 1. Camera frame C: x right, y down, z forward;
// camera 2 sits `baseline` along camera 1's x axis with the same orientation.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "canopy/rig/rig_file.hpp"
#include "canopy/sim/world.hpp"

namespace canopy::sim {

struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 380.0, fy = 380.0;  // [px]
  double cx = 319.5, cy = 239.5;  // [px]
  bool IsValid(std::string* error) const;
};

struct StereoRig {
  PinholeCamera camera;
  double baseline_m = 0.095;
  // T_SC1: camera 1 in the body frame S (x forward, y left, z up). The default looks
  // forward from S's origin; a vehicle's mount comes from its rig file.
  Eigen::Isometry3d T_SC1 = rig::camera_mount(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  Eigen::Isometry3d T_SC2() const;
  // A rig file's stereo camera: fx = fy, the principal point at the image centre.
  static StereoRig from(const rig::StereoCameraRig& stereo);
};

struct RenderOptions {
  double max_range_m = 60.0;        // farther surfaces (and the sky) have depth +Inf
  double pixel_noise_stddev = 0.0;  // grey levels of Gaussian noise per pixel
  std::uint64_t texture_seed = 1;
  // 2: the right view renders on a second thread beside the left (the same images as 1,
  // in about half the time where a core is free, as it is while a lockstep graph waits
  // for its frame).
  int threads = 2;
  bool IsValid(std::string* error) const;
};

struct StereoImages {
  std::vector<std::uint8_t> left, right;  // mono8, row-major, width × height
  std::vector<float> depth;  // camera 1, metres along z; +Inf where nothing is in range (REP 117)
};

// Renders one camera at T_WC into `image` (width × height) and, when given, `depth`.
void render_view(const World& world, const PinholeCamera& camera, const Eigen::Isometry3d& T_WC,
                 const RenderOptions& options, std::uint8_t* image, float* depth, std::uint64_t noise_seed);

StereoImages render_stereo(const World& world, const StereoRig& rig, const Eigen::Isometry3d& T_WS,
                           const RenderOptions& options, std::uint64_t frame_seed);

}  // namespace canopy::sim
