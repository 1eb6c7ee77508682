#include "canopy/sim/stereo_camera.hpp"

#include <cmath>
#include <future>
#include <limits>
#include <random>

#include "canopy/fields.hpp"
#include "canopy/sim/texture.hpp"

namespace canopy::sim {

bool PinholeCamera::IsValid(std::string* error) const {
  if (width <= 0 || height <= 0 || !(fx > 0) || !(fy > 0)) {
    if (error != nullptr) *error = "PinholeCamera: width, height, fx and fy must be > 0";
    return false;
  }
  return true;
}

Eigen::Isometry3d StereoRig::T_SC2() const { return T_SC1 * Eigen::Translation3d(baseline_m, 0, 0); }

StereoRig StereoRig::from(const rig::StereoCameraRig& stereo) {
  StereoRig r;
  r.camera.width = stereo.width;
  r.camera.height = stereo.height;
  r.camera.fx = r.camera.fy = stereo.focal_px;
  r.camera.cx = (stereo.width - 1) / 2.0;
  r.camera.cy = (stereo.height - 1) / 2.0;
  r.baseline_m = stereo.baseline_m;
  r.T_SC1 = stereo.T_SC1;
  return r;
}

void render_view(const World& world, const PinholeCamera& camera, const Eigen::Isometry3d& T_WC,
                 const RenderOptions& options, std::uint8_t* image, float* depth, std::uint64_t noise_seed) {
  const Eigen::Matrix3d R = T_WC.rotation();
  const Eigen::Vector3d origin = T_WC.translation();
  const Eigen::Vector3d light = Eigen::Vector3d(0.4, 0.3, 0.866).normalized();
  std::mt19937_64 rng(noise_seed);
  std::normal_distribution<double> noise(0.0,
                                         options.pixel_noise_stddev > 0 ? options.pixel_noise_stddev : 1.0);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d ray_c((u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, 1.0);
      const double norm = ray_c.norm();
      const Eigen::Vector3d ray_w = R * (ray_c / norm);
      const auto hit = world.cast(origin, ray_w, options.max_range_m);
      double intensity;
      float z = std::numeric_limits<float>::infinity();
      if (hit) {
        intensity = surface_intensity(hit->point, hit->surface, hit->tree, options.texture_seed);
        if (hit->surface == Surface::trunk) {
          const Tree& t = world.forest().trees[static_cast<std::size_t>(hit->tree)];
          const Eigen::Vector3d normal(hit->point.x() - t.x, hit->point.y() - t.y, 0);
          intensity *= 0.55 + 0.45 * std::max(0.0, normal.normalized().dot(light));
        }
        z = static_cast<float>(hit->distance / norm);  // along the optical axis
      } else {
        intensity = sky_intensity(ray_w);
      }
      if (options.pixel_noise_stddev > 0) intensity += noise(rng);
      const std::size_t index = static_cast<std::size_t>(v) * camera.width + u;
      image[index] = static_cast<std::uint8_t>(std::clamp(std::lround(intensity), 0L, 255L));
      if (depth != nullptr) depth[index] = z;
    }
  }
}

bool RenderOptions::IsValid(std::string* error) const {
  const auto fail = [error](const auto&... parts) { return invalid(error, "RenderOptions: ", parts...); };
  if (!(max_range_m > 0)) return fail("max_range_m must be > 0, got ", max_range_m);
  if (!(pixel_noise_stddev >= 0)) return fail("pixel_noise_stddev must be >= 0, got ", pixel_noise_stddev);
  if (threads != 1 && threads != 2) return fail("threads must be 1 or 2, got ", threads);
  return true;
}

StereoImages render_stereo(const World& world, const StereoRig& rig, const Eigen::Isometry3d& T_WS,
                           const RenderOptions& options, std::uint64_t frame_seed) {
  const std::size_t pixels = static_cast<std::size_t>(rig.camera.width) * rig.camera.height;
  StereoImages images{std::vector<std::uint8_t>(pixels), std::vector<std::uint8_t>(pixels),
                      std::vector<float>(pixels)};
  auto render_right = [&] {
    render_view(world, rig.camera, T_WS * rig.T_SC2(), options, images.right.data(), nullptr,
                frame_seed * 2 + 1);
  };
  std::future<void> right;
  if (options.threads > 1) right = std::async(std::launch::async, render_right);
  render_view(world, rig.camera, T_WS * rig.T_SC1, options, images.left.data(), images.depth.data(),
              frame_seed * 2);
  if (right.valid()) {
    right.get();
  } else {
    render_right();
  }
  return images;
}

}  // namespace canopy::sim
