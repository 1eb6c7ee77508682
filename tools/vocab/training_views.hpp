// Views of the simulated forest described as the VIO frontend describes its frames: what
// canopy-vocab trains the place-recognition vocabulary on, and what its tests query.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "canopy/estimator/slam/vocabulary.hpp"
#include "canopy/estimator/vio/stereo_frontend.hpp"
#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"

namespace canopy::vocab {

// The frontend's ORB descriptors of one image (its keypoints' descriptors).
std::vector<estimator::slam::Descriptor> descriptors_of(const estimator::vio::StereoFrontend& frontend,
                                                        const estimator::vio::GrayImage& image);

// The stereo camera of a rig file, as the simulator renders it and the frontend reads it.
class ViewCamera {
 public:
  explicit ViewCamera(const std::string& rig_file);
  // The frontend's ORB descriptors of camera 1's image with the body at T_WS.
  std::vector<estimator::slam::Descriptor> describe(const sim::World& world, const Eigen::Isometry3d& T_WS,
                                                    std::uint64_t frame_seed) const;

 private:
  sim::StereoRig rig_;
  estimator::vio::StereoCamera camera_;
  std::unique_ptr<estimator::vio::StereoFrontend> frontend_;
};

// A pose among the trunks (at least 1 m from every trunk's surface, within the inner 80 %
// of the forest), 1–2.5 m up, any heading, pitched within ±10°: what a drone flying the
// forest sees.
Eigen::Isometry3d free_pose(const sim::Forest& forest, std::mt19937_64& rng);

// The frontend's descriptors of every `stride`-th left image of a EuRoC mav0/ folder (as
// recorded: unrectified); throws std::runtime_error naming what is missing or malformed.
std::vector<std::vector<estimator::slam::Descriptor>> describe_euroc(const std::string& mav0_dir, int stride);

}  // namespace canopy::vocab
