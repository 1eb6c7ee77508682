#include "training_views.hpp"

#include <cmath>

#include "canopy/dataset/euroc.hpp"
#include "canopy/rig/rig_file.hpp"

namespace canopy::vocab {

std::vector<estimator::slam::Descriptor> descriptors_of(const estimator::vio::StereoFrontend& frontend,
                                                        const estimator::vio::GrayImage& image) {
  std::vector<estimator::slam::Descriptor> descriptors;
  for (const auto& k : frontend.detect_keypoints(image)) descriptors.push_back(k.descriptor);
  return descriptors;
}

ViewCamera::ViewCamera(const std::string& rig_file)
    : rig_(sim::StereoRig::from(rig::read_rig_file(rig_file).stereo)) {
  camera_.fx = rig_.camera.fx;
  camera_.fy = rig_.camera.fy;
  camera_.cx = rig_.camera.cx;
  camera_.cy = rig_.camera.cy;
  camera_.baseline_m = rig_.baseline_m;
  camera_.width = rig_.camera.width;
  camera_.height = rig_.camera.height;
  frontend_ = std::make_unique<estimator::vio::StereoFrontend>(estimator::vio::FrontendOptions{}, camera_);
}

std::vector<estimator::slam::Descriptor> ViewCamera::describe(const sim::World& world,
                                                              const Eigen::Isometry3d& T_WS,
                                                              std::uint64_t frame_seed) const {
  const auto frame = sim::render_stereo(world, rig_, T_WS, {}, frame_seed);
  return descriptors_of(*frontend_, {camera_.width, camera_.height, camera_.width, frame.left.data()});
}

Eigen::Isometry3d free_pose(const sim::Forest& forest, std::mt19937_64& rng) {
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * double(rng() >> 11) * 0x1.0p-53; };
  const double half = 0.4 * forest.options.size_m;
  for (;;) {
    const Eigen::Vector3d p(uniform(-half, half), uniform(-half, half), uniform(1.0, 2.5));
    bool clear = true;
    for (const auto& t : forest.trees) clear = clear && std::hypot(t.x - p.x(), t.y - p.y()) > t.radius + 1.0;
    if (!clear) continue;
    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.translation() = p;
    T_WS.linear() = (Eigen::AngleAxisd(uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(uniform(-0.17, 0.17), Eigen::Vector3d::UnitY()))
                        .toRotationMatrix();
    return T_WS;
  }
}

std::vector<std::vector<estimator::slam::Descriptor>> describe_euroc(const std::string& mav0_dir,
                                                                     int stride) {
  const dataset::EurocSequence sequence = dataset::read_euroc(mav0_dir);
  estimator::vio::StereoCamera camera;  // only the image size matters for detection
  camera.width = sequence.calibration.cam0.width;
  camera.height = sequence.calibration.cam0.height;
  camera.fx = camera.fy = 1;
  camera.baseline_m = 1;
  const estimator::vio::StereoFrontend frontend({}, camera);
  std::vector<std::vector<estimator::slam::Descriptor>> images;
  for (std::size_t i = 0; i < sequence.frames.size(); i += static_cast<std::size_t>(stride)) {
    const auto pixels = dataset::load_mono8(sequence.frames[i].left_path, camera.width, camera.height);
    images.push_back(descriptors_of(frontend, {camera.width, camera.height, camera.width, pixels.data()}));
  }
  return images;
}

}  // namespace canopy::vocab
