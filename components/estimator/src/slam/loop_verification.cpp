#include "canopy/estimator/slam/loop_verification.hpp"

#include <algorithm>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

namespace {

struct Match {
  std::size_t landmark, keypoint;
};

// Each landmark to its nearest keypoint by descriptor, when close enough and clearly the
// best; a keypoint keeps only its closest landmark.
std::vector<Match> match_descriptors(const std::vector<Landmark3d>& landmarks,
                                     const std::vector<vio::Keypoint>& keypoints,
                                     const LoopVerificationOptions& o) {
  std::vector<int> owner(keypoints.size(), -1),
      owner_distance(keypoints.size(), std::numeric_limits<int>::max());
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    int best = -1, best_d = std::numeric_limits<int>::max(), second_d = std::numeric_limits<int>::max();
    for (std::size_t k = 0; k < keypoints.size(); ++k) {
      const int d = vio::hamming_distance(landmarks[l].descriptor, keypoints[k].descriptor);
      if (d < best_d) {
        second_d = best_d, best_d = d, best = static_cast<int>(k);
      } else if (d < second_d) {
        second_d = d;
      }
    }
    if (best < 0 || best_d > o.max_hamming || best_d >= o.ratio * second_d) continue;
    if (best_d < owner_distance[best]) owner[best] = static_cast<int>(l), owner_distance[best] = best_d;
  }
  std::vector<Match> matches;
  for (std::size_t k = 0; k < keypoints.size(); ++k)
    if (owner[k] >= 0) matches.push_back({static_cast<std::size_t>(owner[k]), k});
  return matches;
}

}  // namespace

bool LoopVerificationOptions::IsValid(std::string* error) const {
  if (max_hamming < 1 || max_hamming > 256)
    return invalid(error, "LoopVerificationOptions: max_hamming must be in [1, 256], got ", max_hamming);
  if (!(ratio > 0 && ratio <= 1))
    return invalid(error, "LoopVerificationOptions: ratio must be in (0, 1], got ", ratio);
  if (ransac_iterations < 1)
    return invalid(error, "LoopVerificationOptions: ransac_iterations must be >= 1, got ", ransac_iterations);
  if (!(ransac_threshold_px > 0))
    return invalid(error, "LoopVerificationOptions: ransac_threshold_px must be > 0, got ",
                   ransac_threshold_px);
  if (min_inliers < 4)
    return invalid(error, "LoopVerificationOptions: min_inliers must be >= 4, got ", min_inliers);
  if (!(min_inlier_ratio >= 0 && min_inlier_ratio <= 1))
    return invalid(error, "LoopVerificationOptions: min_inlier_ratio must be in [0, 1], got ",
                   min_inlier_ratio);
  if (!(stereo_tolerance > 0))
    return invalid(error, "LoopVerificationOptions: stereo_tolerance must be > 0, got ", stereo_tolerance);
  if (!(min_stereo_consistent >= 0 && min_stereo_consistent <= 1))
    return invalid(error, "LoopVerificationOptions: min_stereo_consistent must be in [0, 1], got ",
                   min_stereo_consistent);
  return true;
}

LoopVerification verify_loop(const std::vector<Landmark3d>& candidate,
                             const std::vector<vio::Keypoint>& current, const vio::StereoCamera& camera,
                             const LoopVerificationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  LoopVerification v;
  const std::vector<Match> matches = match_descriptors(candidate, current, options);
  v.matches = static_cast<int>(matches.size());
  if (v.matches < options.min_inliers) return v;

  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const Match& m : matches) {
    const Eigen::Vector3d& p = candidate[m.landmark].p_C;
    object.emplace_back(p.x(), p.y(), p.z());
    image.emplace_back(current[m.keypoint].uv.x(), current[m.keypoint].uv.y());
  }
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  cv::Mat rvec, tvec;
  std::vector<int> inlier_indices;
  cv::theRNG().state = options.seed;  // RANSAC's samples: the same verdict every run
  const bool solved = cv::solvePnPRansac(
      object, image, K, cv::noArray(), rvec, tvec, false, options.ransac_iterations,
      static_cast<float>(options.ransac_threshold_px), 0.999, inlier_indices, cv::SOLVEPNP_EPNP);
  v.verdict = LoopVerdict::too_few_inliers;
  if (!solved || static_cast<int>(inlier_indices.size()) < options.min_inliers) {
    v.inliers = static_cast<int>(inlier_indices.size());
    return v;
  }
  // Refined on the inliers (Levenberg–Marquardt on the reprojection error), then the
  // inliers counted again at the refined pose.
  std::vector<cv::Point3d> inlier_object;
  std::vector<cv::Point2d> inlier_image;
  for (const int i : inlier_indices) inlier_object.push_back(object[i]), inlier_image.push_back(image[i]);
  cv::solvePnPRefineLM(inlier_object, inlier_image, K, cv::noArray(), rvec, tvec);
  Eigen::Isometry3d T_CnewCold = Eigen::Isometry3d::Identity();
  T_CnewCold.linear() =
      vio::exp_so3(Eigen::Vector3d(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)));
  T_CnewCold.translation() = Eigen::Vector3d(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  v.T_ColdCnew = T_CnewCold.inverse();
  std::vector<const Match*> inliers;
  for (const Match& m : matches) {
    const Eigen::Vector3d p = T_CnewCold * candidate[m.landmark].p_C;
    if (p.z() > 0 && (camera.project(p) - current[m.keypoint].uv).norm() < options.ransac_threshold_px)
      inliers.push_back(&m);
  }
  v.inliers = static_cast<int>(inliers.size());
  if (v.inliers < options.min_inliers) return v;
  if (v.inliers < options.min_inlier_ratio * v.matches) {
    v.verdict = LoopVerdict::low_inlier_ratio;
    return v;
  }
  for (const Match* m : inliers) {
    const vio::Keypoint& k = current[m->keypoint];
    if (!k.has_stereo()) continue;
    ++v.stereo_inliers;
    const double stereo_z = vio::triangulate(camera, k.uv, k.right_u).z();
    const double pose_z = (T_CnewCold * candidate[m->landmark].p_C).z();
    v.stereo_consistent += std::abs(pose_z - stereo_z) <= options.stereo_tolerance * stereo_z;
  }
  v.verdict = v.stereo_consistent >= options.min_stereo_consistent * v.stereo_inliers
                  ? LoopVerdict::accepted
                  : LoopVerdict::stereo_inconsistent;
  return v;
}

}  // namespace canopy::estimator::slam
