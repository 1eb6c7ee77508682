#include "canopy/estimator/slam/loop_verification.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <tuple>

#include "canopy/estimator/vio/so3.hpp"

namespace canopy::estimator::slam {

namespace {

constexpr double kMinSampleSeparationM = 0.3;  // a two-point sample's horizontal extent
constexpr double kConfidence = 0.999;          // RANSAC stops once a better pose is this unlikely
constexpr int kRefinementIterations = 6;
constexpr int kGuidedRounds = 2;
constexpr double kMinDepthM = 0.1;  // in front of the current camera
constexpr double kMaxRangeSigmaShare = 0.25;

// A point measured by the stereo pair: its position and how uncertain it is along its
// ray (depth from disparity) and across it (the keypoint's pixel).
struct StereoPoint {
  Eigen::Vector3d p_C = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // through the estimate
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double range_sigma_m = 0;
};

// In front of the camera, with its stereo depth known well enough to place it.
bool placeable(const Eigen::Vector3d& p_C, const vio::StereoCamera& camera,
               const LoopVerificationOptions& o) {
  return p_C.allFinite() && p_C.z() > kMinDepthM &&
         p_C.z() * o.disparity_sigma_px / (camera.fx * camera.baseline_m) <= o.max_relative_depth_sigma;
}

StereoPoint stereo_point(const Eigen::Vector3d& p_C, const Eigen::Isometry3d& T_WC,
                         const vio::StereoCamera& camera, const LoopVerificationOptions& o) {
  StereoPoint s;
  s.p_C = p_C;
  s.p_W = T_WC * p_C;
  const double z = p_C.z(), range = p_C.norm();
  const Eigen::Vector3d ray = p_C / range;
  const double depth_sigma = z * z * o.disparity_sigma_px / (camera.fx * camera.baseline_m);
  s.range_sigma_m = depth_sigma * range / z;
  const double lateral_sigma = o.pixel_sigma_px * z / camera.fx;
  const Eigen::Matrix3d along = ray * ray.transpose();
  s.covariance = s.range_sigma_m * s.range_sigma_m * along +
                 lateral_sigma * lateral_sigma * (Eigen::Matrix3d::Identity() - along);
  return s;
}

struct Candidate {
  int landmark, keypoint;
};

// Each landmark's nearest keypoints by descriptor, up to candidates_per_landmark within
// max_hamming.
std::vector<Candidate> candidate_matches(const std::vector<Landmark3d>& landmarks,
                                         const std::vector<vio::Keypoint>& keypoints,
                                         const LoopVerificationOptions& o, int* landmarks_matched) {
  std::vector<Candidate> candidates;
  std::vector<std::pair<int, int>> nearest;  // (distance, keypoint)
  *landmarks_matched = 0;
  for (std::size_t l = 0; l < landmarks.size(); ++l) {
    nearest.clear();
    for (std::size_t k = 0; k < keypoints.size(); ++k) {
      const int d = vio::hamming_distance(landmarks[l].descriptor, keypoints[k].descriptor);
      if (d <= o.max_hamming) nearest.emplace_back(d, static_cast<int>(k));
    }
    const auto keep =
        std::min<std::size_t>(nearest.size(), static_cast<std::size_t>(o.candidates_per_landmark));
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep), nearest.end());
    for (std::size_t i = 0; i < keep; ++i) candidates.push_back({static_cast<int>(l), nearest[i].second});
    *landmarks_matched += keep > 0;
  }
  return candidates;
}

// Scores poses T_CnewCold against the candidate matches.
class PoseScorer {
 public:
  // `placed[l]` is `landmarks[l]` as the old keyframe saw it (its descriptor).
  PoseScorer(const std::vector<Landmark3d>& placed, const std::vector<StereoPoint>& landmarks,
             const std::vector<vio::Keypoint>& keypoints, const std::vector<Candidate>& candidates,
             const vio::StereoCamera& camera, const Eigen::Isometry3d& T_WCold,
             const LoopVerificationOptions& o)
      : placed_(placed),
        landmarks_(landmarks),
        keypoints_(keypoints),
        candidates_(candidates),
        camera_(camera),
        T_WCold_(T_WCold),
        o_(o) {}

  // Mahalanobis² of candidate c at the pose, +inf when it is behind the camera or
  // clearly outside any inlier ellipse.
  double mahalanobis2(const Eigen::Isometry3d& T_CnewCold, const Candidate& c) const {
    const StereoPoint& l = landmarks_[static_cast<std::size_t>(c.landmark)];
    const Eigen::Vector3d q = T_CnewCold * l.p_C;
    // Behind the camera, or so near it that the landmark's depth uncertainty spans a
    // large part of the view (no linear error model holds there).
    if (q.z() < kMinDepthM || l.range_sigma_m > kMaxRangeSigmaShare * q.norm())
      return std::numeric_limits<double>::infinity();
    const Eigen::Vector2d e = camera_.project(q) - keypoints_[static_cast<std::size_t>(c.keypoint)].uv;
    // A bound on the projected covariance first: most candidates are far off.
    if (e.squaredNorm() > gate_radius2(l, q)) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix2d S = projected_covariance(T_CnewCold, l, q);
    return e.dot(S.inverse() * e);
  }

  // Search by projection: the candidates plus, for each landmark, its nearest keypoints
  // in descriptor among those inside its inlier ellipse at the pose (up to
  // candidates_per_landmark within max_hamming). A revisit changes descriptors enough
  // that the right keypoint is often not among a landmark's nearest over the whole
  // image, but it is among the nearest where the pose says the landmark is.
  std::vector<Candidate> guided_matches(const Eigen::Isometry3d& T_CnewCold) const {
    std::vector<Candidate> matches = candidates_;
    std::vector<std::pair<int, int>> nearest;  // (distance, keypoint)
    const auto keep_at_most = static_cast<std::size_t>(o_.candidates_per_landmark);
    for (std::size_t l = 0; l < landmarks_.size(); ++l) {
      nearest.clear();
      const Eigen::Vector3d q = T_CnewCold * landmarks_[l].p_C;
      if (q.z() < kMinDepthM) continue;
      const Eigen::Vector2d uv = camera_.project(q);
      const double radius2 = gate_radius2(landmarks_[l], q);
      for (std::size_t k = 0; k < keypoints_.size(); ++k) {
        if ((keypoints_[k].uv - uv).squaredNorm() > radius2) continue;
        const int d = vio::hamming_distance(placed_[l].descriptor, keypoints_[k].descriptor);
        const Candidate c{static_cast<int>(l), static_cast<int>(k)};
        if (d <= o_.max_hamming && mahalanobis2(T_CnewCold, c) <= o_.inlier_chi2)
          nearest.emplace_back(d, c.keypoint);
      }
      const std::size_t keep = std::min(nearest.size(), keep_at_most);
      std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep), nearest.end());
      for (std::size_t i = 0; i < keep; ++i) matches.push_back({static_cast<int>(l), nearest[i].second});
    }
    return matches;
  }

  // The landmarks that agree with the pose, each with its best candidate, a keypoint
  // given to one landmark only.
  std::vector<Candidate> inliers(const Eigen::Isometry3d& T_CnewCold) const {
    std::vector<double> best(landmarks_.size(), std::numeric_limits<double>::infinity());
    std::vector<int> best_keypoint(landmarks_.size(), -1);
    for (const Candidate& c : candidates_) {
      const double m2 = mahalanobis2(T_CnewCold, c);
      const auto l = static_cast<std::size_t>(c.landmark);
      if (m2 <= o_.inlier_chi2 && m2 < best[l]) best[l] = m2, best_keypoint[l] = c.keypoint;
    }
    std::vector<double> owner_m2(keypoints_.size(), std::numeric_limits<double>::infinity());
    std::vector<int> owner(keypoints_.size(), -1);
    for (std::size_t l = 0; l < landmarks_.size(); ++l) {
      const int k = best_keypoint[l];
      if (k >= 0 && best[l] < owner_m2[static_cast<std::size_t>(k)])
        owner_m2[static_cast<std::size_t>(k)] = best[l],
        owner[static_cast<std::size_t>(k)] = static_cast<int>(l);
    }
    std::vector<Candidate> result;
    for (std::size_t k = 0; k < keypoints_.size(); ++k)
      if (owner[k] >= 0) result.push_back({owner[k], static_cast<int>(k)});
    return result;
  }

  using Matrix4 = Eigen::Matrix4d;
  using Vector4 = Eigen::Vector4d;

  // The normal equations of the inliers' Mahalanobis distances in the four degrees of
  // freedom a loop corrects — the current camera's yaw about W's z and its centre in W
  // (roll and pitch stay the estimate's: gravity fixes them, and a flat band of ground
  // points would otherwise trade them for yaw): each inlier's pixel, and its disparity
  // where the current frame has a stereo match, against the landmark placed in W by the
  // old estimate (its depth uncertain along its ray). H is the information the inliers
  // give the correction.
  std::pair<Matrix4, Vector4> normal_equations(const Eigen::Isometry3d& T_WCnew,
                                               const std::vector<Candidate>& inliers) const {
    const double fb = camera_.fx * camera_.baseline_m;
    const Eigen::Matrix3d R_CW = T_WCnew.linear().transpose();
    const Eigen::Matrix3d R_CnewCold = R_CW * T_WCold_.linear();
    const double pixel_var = o_.pixel_sigma_px * o_.pixel_sigma_px;
    Matrix4 H = Matrix4::Zero();
    Vector4 g = Vector4::Zero();
    for (const Candidate& c : inliers) {
      const StereoPoint& l = landmarks_[static_cast<std::size_t>(c.landmark)];
      const vio::Keypoint& k = keypoints_[static_cast<std::size_t>(c.keypoint)];
      const Eigen::Vector3d from_centre = l.p_W - T_WCnew.translation();
      const Eigen::Vector3d q = R_CW * from_centre;
      if (q.z() < kMinDepthM) continue;
      Eigen::Matrix3d dm_dq;  // (u, v, disparity) of a point q
      dm_dq.topRows<2>() = projection_jacobian(q);
      dm_dq.row(2) << 0, 0, -fb / (q.z() * q.z());
      Eigen::Vector3d e;
      e.head<2>() = camera_.project(q) - k.uv;
      e(2) = fb / q.z() - (k.uv.x() - k.right_u);
      Eigen::Matrix3d S = dm_dq * R_CnewCold * l.covariance * R_CnewCold.transpose() * dm_dq.transpose();
      S.diagonal() += Eigen::Vector3d(pixel_var, pixel_var, o_.disparity_sigma_px * o_.disparity_sigma_px);
      Eigen::Matrix<double, 3, 4> dq;  // R_WC ← exp(δψ z) R_WC, centre ← centre + δc
      dq << -R_CW * Eigen::Vector3d::UnitZ().cross(from_centre), -R_CW;
      const Eigen::Matrix<double, 3, 4> J = dm_dq * dq;
      const int rows = k.has_stereo() ? 3 : 2;
      const Eigen::MatrixXd W = S.topLeftCorner(rows, rows).inverse();
      H += J.topRows(rows).transpose() * W * J.topRows(rows);
      g += J.topRows(rows).transpose() * W * e.head(rows);
    }
    return {H, g};
  }

  // Gauss–Newton on the inliers.
  Eigen::Isometry3d refine(const Eigen::Isometry3d& T_CnewCold, const std::vector<Candidate>& inliers) const {
    if (inliers.size() < 4) return T_CnewCold;
    Eigen::Isometry3d T_WCnew = T_WCold_ * T_CnewCold.inverse();
    for (int iteration = 0; iteration < kRefinementIterations; ++iteration) {
      const auto [H, g] = normal_equations(T_WCnew, inliers);
      const Eigen::LDLT<Matrix4> solver(H);
      if (solver.info() != Eigen::Success) break;
      const Vector4 step = -solver.solve(g);
      if (!step.allFinite()) break;
      T_WCnew.linear() = Eigen::AngleAxisd(step(0), Eigen::Vector3d::UnitZ()) * T_WCnew.linear();
      T_WCnew.translation() += step.tail<3>();
      if (step.norm() < 1e-9) break;
    }
    return T_WCnew.inverse() * T_WCold_;
  }

  // How well the inliers fix the correction: the standard deviations of the current
  // camera's yaw [rad] and of its centre (largest direction) [m].
  std::pair<double, double> correction_sigmas(const Eigen::Isometry3d& T_CnewCold,
                                              const std::vector<Candidate>& inliers) const {
    const Matrix4 H = normal_equations(T_WCold_ * T_CnewCold.inverse(), inliers).first;
    const Eigen::FullPivLU<Matrix4> lu(H);
    if (!lu.isInvertible())
      return {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
    const Matrix4 covariance = lu.inverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> position(covariance.bottomRightCorner<3, 3>());
    return {std::sqrt(std::max(0.0, covariance(0, 0))),
            std::sqrt(std::max(0.0, position.eigenvalues().maxCoeff()))};
  }

  // The disparity the pose predicts for an inlier and how uncertain that prediction is.
  std::pair<double, double> predicted_disparity(const Eigen::Isometry3d& T_CnewCold,
                                                const Candidate& c) const {
    const StereoPoint& l = landmarks_[static_cast<std::size_t>(c.landmark)];
    const Eigen::Vector3d q = T_CnewCold * l.p_C;
    const double fb = camera_.fx * camera_.baseline_m;
    const double along_z = std::abs((T_CnewCold.linear() * l.p_C.normalized()).z());
    return {fb / q.z(), fb / (q.z() * q.z()) * along_z * l.range_sigma_m};
  }

 private:
  // The squared pixel radius no inlier of landmark l, seen at q, can lie beyond: a bound
  // on its projected covariance times the inlier threshold.
  double gate_radius2(const StereoPoint& l, const Eigen::Vector3d& q) const {
    const double spread = 2 * camera_.fx / q.z();
    return o_.inlier_chi2 * (o_.pixel_sigma_px * o_.pixel_sigma_px + spread * spread * l.covariance.trace());
  }
  Eigen::Matrix<double, 2, 3> projection_jacobian(const Eigen::Vector3d& q) const {
    Eigen::Matrix<double, 2, 3> J;
    const double iz = 1.0 / q.z();
    J << camera_.fx * iz, 0, -camera_.fx * q.x() * iz * iz, 0, camera_.fy * iz, -camera_.fy * q.y() * iz * iz;
    return J;
  }
  Eigen::Matrix2d projected_covariance(const Eigen::Isometry3d& T_CnewCold, const StereoPoint& l,
                                       const Eigen::Vector3d& q) const {
    const Eigen::Matrix<double, 2, 3> J = projection_jacobian(q) * T_CnewCold.linear();
    return o_.pixel_sigma_px * o_.pixel_sigma_px * Eigen::Matrix2d::Identity() +
           J * l.covariance * J.transpose();
  }

  const std::vector<Landmark3d>& placed_;
  const std::vector<StereoPoint>& landmarks_;
  const std::vector<vio::Keypoint>& keypoints_;
  const std::vector<Candidate>& candidates_;
  const vio::StereoCamera& camera_;
  Eigen::Isometry3d T_WCold_;
  const LoopVerificationOptions& o_;
};

// The correction D of the current estimate (a yaw about W's z and a translation) that
// maps the sample's current points onto the landmarks: A ≈ D B. Empty when the sample is
// degenerate or its distances disagree beyond the stereo noise.
std::optional<Eigen::Isometry3d> two_point_correction(const StereoPoint& a1, const StereoPoint& a2,
                                                      const StereoPoint& b1, const StereoPoint& b2) {
  const Eigen::Vector3d dA = a1.p_W - a2.p_W, dB = b1.p_W - b2.p_W;
  if (dB.head<2>().norm() < kMinSampleSeparationM || dA.head<2>().norm() < kMinSampleSeparationM)
    return std::nullopt;
  const double tolerance =
      3 * std::sqrt(a1.range_sigma_m * a1.range_sigma_m + a2.range_sigma_m * a2.range_sigma_m +
                    b1.range_sigma_m * b1.range_sigma_m + b2.range_sigma_m * b2.range_sigma_m);
  if (std::abs(dA.norm() - dB.norm()) > tolerance || std::abs(dA.z() - dB.z()) > tolerance)
    return std::nullopt;
  const double yaw = std::atan2(dA.y(), dA.x()) - std::atan2(dB.y(), dB.x());
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  D.translation() = 0.5 * (a1.p_W + a2.p_W) - D.linear() * (0.5 * (b1.p_W + b2.p_W));
  return D;
}

}  // namespace

bool LoopVerificationOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* what, auto value) {
    return invalid(error, "LoopVerificationOptions: ", what, ", got ", value);
  };
  if (max_hamming < 1 || max_hamming > 256) return fail("max_hamming must be in [1, 256]", max_hamming);
  if (candidates_per_landmark < 1)
    return fail("candidates_per_landmark must be >= 1", candidates_per_landmark);
  if (ransac_iterations < 1) return fail("ransac_iterations must be >= 1", ransac_iterations);
  if (!(pixel_sigma_px > 0)) return fail("pixel_sigma_px must be > 0", pixel_sigma_px);
  if (!(disparity_sigma_px > 0)) return fail("disparity_sigma_px must be > 0", disparity_sigma_px);
  if (!(inlier_chi2 > 0)) return fail("inlier_chi2 must be > 0", inlier_chi2);
  if (!(max_relative_depth_sigma > 0))
    return fail("max_relative_depth_sigma must be > 0", max_relative_depth_sigma);
  if (min_inliers < 4) return fail("min_inliers must be >= 4", min_inliers);
  if (!(min_stereo_consistent >= 0 && min_stereo_consistent <= 1))
    return fail("min_stereo_consistent must be in [0, 1]", min_stereo_consistent);
  return true;
}

LoopVerification verify_loop(const std::vector<Landmark3d>& candidate,
                             const std::vector<vio::Keypoint>& current, const vio::StereoCamera& camera,
                             const LoopPrior& prior, const LoopVerificationOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  LoopVerification v;
  // Landmarks whose stereo depth is too uncertain to place them (far ones) take no part.
  std::vector<Landmark3d> placed;
  for (const Landmark3d& l : candidate)
    if (placeable(l.p_C, camera, options)) placed.push_back(l);
  const std::vector<Candidate> candidates = candidate_matches(placed, current, options, &v.matches);
  if (v.matches < options.min_inliers) return v;

  std::vector<StereoPoint> landmarks;
  landmarks.reserve(placed.size());
  for (const Landmark3d& l : placed) landmarks.push_back(stereo_point(l.p_C, prior.T_WCold, camera, options));
  std::vector<std::optional<StereoPoint>> measured(current.size());
  for (std::size_t k = 0; k < current.size(); ++k) {
    if (!current[k].has_stereo()) continue;
    const Eigen::Vector3d p = vio::triangulate(camera, current[k].uv, current[k].right_u);
    if (placeable(p, camera, options)) measured[k] = stereo_point(p, prior.T_WCnew, camera, options);
  }
  std::vector<Candidate> sampleable;
  for (const Candidate& c : candidates)
    if (measured[static_cast<std::size_t>(c.keypoint)]) sampleable.push_back(c);

  const PoseScorer scorer(placed, landmarks, current, candidates, camera, prior.T_WCold, options);
  const Eigen::Vector3d centre = prior.T_WCnew.translation();
  const auto pose_of = [&](const Eigen::Isometry3d& D) {  // T_CnewCold
    return (prior.T_WCold.inverse() * D * prior.T_WCnew).inverse();
  };
  // The correction a pose makes to the current camera's estimate, against the budget.
  const auto within_budget = [&](const Eigen::Isometry3d& T_CnewCold) {
    const Eigen::Isometry3d T_WCnew = prior.T_WCold * T_CnewCold.inverse();
    const Eigen::Matrix3d turn = T_WCnew.linear() * prior.T_WCnew.linear().transpose();
    return std::abs(vio::yaw_of(turn)) <= prior.max_yaw_error_rad &&
           (T_WCnew.translation() - centre).norm() <= prior.max_position_error_m;
  };
  v.verdict = LoopVerdict::too_few_inliers;
  std::vector<Candidate> best;
  Eigen::Isometry3d best_pose = Eigen::Isometry3d::Identity();
  std::mt19937_64 rng(options.seed);  // the same samples, so the same verdict, every run
  const std::size_t n = sampleable.size();
  int needed = options.ransac_iterations;
  for (; n >= 2 && v.samples < std::min(needed, options.ransac_iterations); ++v.samples) {
    const Candidate& c1 = sampleable[rng() % n];
    const Candidate& c2 = sampleable[rng() % n];
    if (c1.landmark == c2.landmark || c1.keypoint == c2.keypoint) continue;
    const auto D = two_point_correction(
        landmarks[static_cast<std::size_t>(c1.landmark)], landmarks[static_cast<std::size_t>(c2.landmark)],
        *measured[static_cast<std::size_t>(c1.keypoint)], *measured[static_cast<std::size_t>(c2.keypoint)]);
    if (!D) continue;
    Eigen::Isometry3d pose = pose_of(*D);
    if (!within_budget(pose)) continue;
    std::vector<Candidate> inliers = scorer.inliers(pose);
    if (inliers.size() <= best.size()) continue;
    // A better pose: refined on its inliers until they stop growing (local optimisation).
    // Where the refinement leaves the budget, the evidence puts the place beyond it: a
    // pose held inside only by the gate is not taken.
    bool beyond_budget = false;
    for (int round = 0; round < 2 && !beyond_budget; ++round) {
      const Eigen::Isometry3d refined = scorer.refine(pose, inliers);
      beyond_budget = !within_budget(refined);
      if (beyond_budget) break;
      std::vector<Candidate> more = scorer.inliers(refined);
      if (more.size() < inliers.size()) break;
      pose = refined, inliers = std::move(more);
    }
    if (beyond_budget) continue;
    best = std::move(inliers), best_pose = pose;
    const double w = static_cast<double>(best.size()) / static_cast<double>(n);
    needed = w >= 1 ? 1 : static_cast<int>(std::ceil(std::log(1 - kConfidence) / std::log(1 - w * w)));
  }
  // A pose half the needed landmarks agree with is worth searching around: its inliers
  // grown by search by projection, refined while they grow. As above, where the
  // refinement leaves the budget the place is beyond it, and nothing is verified.
  if (2 * best.size() >= static_cast<std::size_t>(options.min_inliers)) {
    for (int round = 0; round < kGuidedRounds; ++round) {
      const std::vector<Candidate> guided = scorer.guided_matches(best_pose);
      const PoseScorer guided_scorer(placed, landmarks, current, guided, camera, prior.T_WCold, options);
      const Eigen::Isometry3d refined = scorer.refine(best_pose, guided_scorer.inliers(best_pose));
      if (!within_budget(refined)) {
        best.clear();
        break;
      }
      std::vector<Candidate> more = guided_scorer.inliers(refined);
      if (more.size() <= best.size()) break;
      best = std::move(more), best_pose = refined;
    }
  }
  v.inliers = static_cast<int>(best.size());
  if (v.inliers < options.min_inliers) return v;
  v.T_ColdCnew = best_pose.inverse();
  std::tie(v.yaw_sigma_rad, v.position_sigma_m) = scorer.correction_sigmas(best_pose, best);
  for (const Candidate& c : best) {
    const vio::Keypoint& k = current[static_cast<std::size_t>(c.keypoint)];
    if (!k.has_stereo()) continue;
    ++v.stereo_inliers;
    const auto [predicted, predicted_sigma] = scorer.predicted_disparity(best_pose, c);
    const double sigma = std::hypot(options.disparity_sigma_px, predicted_sigma);
    v.stereo_consistent += std::abs(predicted - (k.uv.x() - k.right_u)) <= 3 * sigma;
  }
  v.verdict = v.stereo_consistent >= options.min_stereo_consistent * v.stereo_inliers
                  ? LoopVerdict::accepted
                  : LoopVerdict::stereo_inconsistent;
  return v;
}

}  // namespace canopy::estimator::slam
