#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "canopy/rig/euroc_calibration.hpp"

namespace canopy::rig {

struct StereoRectifier::Maps {
  cv::Mat left_x, left_y, right_x, right_y;
};

namespace {

cv::Matx33d camera_matrix(const CameraCalibration& c) { return {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1}; }

}  // namespace

namespace {

// stereoRectify's rotations and projections, and the rectified pair they make.
struct Rectification {
  cv::Mat R1, R2, P1, P2;
  RectifiedStereo stereo;
};

Rectification rectification(const EurocCalibration& calibration) {
  const CameraCalibration &c0 = calibration.cam0, &c1 = calibration.cam1;
  const cv::Size size(c0.width, c0.height);
  // cam0 → cam1 coordinates, through the body frame.
  const Eigen::Isometry3d T_C1C0 = c1.T_BS.inverse() * c0.T_BS;
  cv::Matx33d R;
  cv::Vec3d t;
  for (int r = 0; r < 3; ++r) {
    t[r] = T_C1C0.translation()[r];
    for (int c = 0; c < 3; ++c) R(r, c) = T_C1C0.linear()(r, c);
  }
  const cv::Vec4d d0(c0.distortion.data()), d1(c1.distortion.data());
  Rectification out;
  cv::Mat Q;
  // alpha 0: only valid pixels in the rectified images; the principal points coincide.
  cv::stereoRectify(camera_matrix(c0), d0, camera_matrix(c1), d1, size, R, t, out.R1, out.R2, out.P1, out.P2,
                    Q, cv::CALIB_ZERO_DISPARITY, 0, size);
  RectifiedStereo& r = out.stereo;
  r.width = c0.width;
  r.height = c0.height;
  r.fx = out.P1.at<double>(0, 0);
  r.fy = out.P1.at<double>(1, 1);
  r.cx = out.P1.at<double>(0, 2);
  r.cy = out.P1.at<double>(1, 2);
  r.baseline_m = -out.P2.at<double>(0, 3) / out.P2.at<double>(0, 0);
  // R1 takes cam0 coordinates into the rectified camera 1's: T_S,C1 = T_S,cam0 · R1ᵀ.
  Eigen::Matrix3d rect;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) rect(i, j) = out.R1.at<double>(i, j);
  }
  Eigen::Isometry3d T_cam0_rect = Eigen::Isometry3d::Identity();
  T_cam0_rect.linear() = rect.transpose();
  r.T_SC1 = calibration.imu.T_BS.inverse() * c0.T_BS * T_cam0_rect;
  return out;
}

}  // namespace

RectifiedStereo rectified_stereo(const EurocCalibration& calibration) {
  return rectification(calibration).stereo;
}

StereoRectifier::StereoRectifier(const EurocCalibration& calibration) : maps_(std::make_unique<Maps>()) {
  const Rectification r = rectification(calibration);
  const CameraCalibration &c0 = calibration.cam0, &c1 = calibration.cam1;
  const cv::Size size(c0.width, c0.height);
  const cv::Vec4d d0(c0.distortion.data()), d1(c1.distortion.data());
  cv::initUndistortRectifyMap(camera_matrix(c0), d0, r.R1, r.P1, size, CV_16SC2, maps_->left_x,
                              maps_->left_y);
  cv::initUndistortRectifyMap(camera_matrix(c1), d1, r.R2, r.P2, size, CV_16SC2, maps_->right_x,
                              maps_->right_y);
  rectified_ = r.stereo;
}

StereoRectifier::~StereoRectifier() = default;

void StereoRectifier::rectify(const std::uint8_t* raw_left, const std::uint8_t* raw_right, std::uint8_t* left,
                              std::uint8_t* right) const {
  const int w = rectified_.width, h = rectified_.height;
  const cv::Mat in_left(h, w, CV_8UC1, const_cast<std::uint8_t*>(raw_left));
  const cv::Mat in_right(h, w, CV_8UC1, const_cast<std::uint8_t*>(raw_right));
  cv::Mat out_left(h, w, CV_8UC1, left), out_right(h, w, CV_8UC1, right);
  cv::remap(in_left, out_left, maps_->left_x, maps_->left_y, cv::INTER_LINEAR);
  cv::remap(in_right, out_right, maps_->right_x, maps_->right_y, cv::INTER_LINEAR);
}

}  // namespace canopy::rig
