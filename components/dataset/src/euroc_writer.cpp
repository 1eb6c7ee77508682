#include "canopy/dataset/euroc_writer.hpp"

#include <filesystem>
#include <iomanip>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

namespace canopy::dataset {

namespace {

std::string matrix_rows(const Eigen::Isometry3d& T) {
  std::ostringstream s;
  s << std::setprecision(17);
  const Eigen::Matrix4d m = T.matrix();
  for (int r = 0; r < 4; ++r) {
    s << (r == 0 ? "  data: [" : "         ");
    for (int c = 0; c < 4; ++c) s << m(r, c) << (r == 3 && c == 3 ? "]\n" : ", ");
    if (r < 3) s << "\n";
  }
  return s.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

std::string camera_yaml(const rig::RectifiedStereo& c, const Eigen::Isometry3d& T_SC, double rate_hz,
                        const char* name) {
  std::ostringstream s;
  s << std::setprecision(17) << "%YAML:1.0\n# Rectified " << name << ", written by Canopy's recorder.euroc.\n"
    << "sensor_type: camera\ncomment: " << name << "\n\nT_BS:\n  cols: 4\n  rows: 4\n"
    << matrix_rows(T_SC) << "\nrate_hz: " << rate_hz << "\nresolution: [" << c.width << ", " << c.height
    << "]\ncamera_model: pinhole\nintrinsics: [" << c.fx << ", " << c.fy << ", " << c.cx << ", " << c.cy
    << "] #fu, fv, cu, cv\ndistortion_model: radial-tangential\ndistortion_coefficients: [0.0, 0.0, 0.0, "
       "0.0]\n";
  return s.str();
}

std::string imu_yaml(const rig::ImuCalibration& imu) {
  std::ostringstream s;
  s << std::setprecision(17) << "%YAML:1.0\n# Written by Canopy's recorder.euroc.\nsensor_type: imu\n"
    << "comment: IMU of the recorded run (S = body)\n\nT_BS:\n  cols: 4\n  rows: 4\n"
    << matrix_rows(Eigen::Isometry3d::Identity()) << "rate_hz: " << imu.rate_hz << "\n\n"
    << "gyroscope_noise_density: " << imu.gyro_noise_density << "     # [ rad / s / sqrt(Hz) ]\n"
    << "gyroscope_random_walk: " << imu.gyro_random_walk << "       # [ rad / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_noise_density: " << imu.accel_noise_density << "  # [ m / s^2 / sqrt(Hz) ]\n"
    << "accelerometer_random_walk: " << imu.accel_random_walk << "    # [ m / s^3 / sqrt(Hz) ]\n";
  return s.str();
}

std::ofstream open_csv(const std::filesystem::path& path, const char* header) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << header << '\n' << std::setprecision(17);
  return out;
}

}  // namespace

EurocWriter::EurocWriter(const std::string& directory, const EurocRecording& recording)
    : recording_(recording) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(directory) / "mav0";
  mav0_ = root.string();
  std::error_code error;
  for (const char* sub : {"cam0/data", "cam1/data", "imu0", "state_groundtruth_estimate0"}) {
    fs::create_directories(root / sub, error);
    if (error) throw std::runtime_error((root / sub).string() + ": cannot create (" + error.message() + ")");
  }
  const rig::RectifiedStereo& c = recording.camera;
  write_text(root / "cam0/sensor.yaml", camera_yaml(c, c.T_SC1, recording.camera_rate_hz, "camera 1 (left)"));
  write_text(root / "cam1/sensor.yaml", camera_yaml(c, c.T_SC1 * Eigen::Translation3d(c.baseline_m, 0, 0),
                                                    recording.camera_rate_hz, "camera 2 (right)"));
  write_text(root / "imu0/sensor.yaml", imu_yaml(recording.imu));
  write_text(root / "state_groundtruth_estimate0/sensor.yaml",
             "%YAML:1.0\nsensor_type: visual-inertial\ncomment: the simulator's ground truth of S\n");
  write_text(root / "body.yaml", "%YAML:1.0\ncomment: recorded by Canopy\n");
  cam0_csv_ = open_csv(root / "cam0/data.csv", "#timestamp [ns],filename");
  cam1_csv_ = open_csv(root / "cam1/data.csv", "#timestamp [ns],filename");
  imu_csv_ = open_csv(root / "imu0/data.csv",
                      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  truth_csv_ =
      open_csv(root / "state_groundtruth_estimate0/data.csv",
               "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
               "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
               "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
               "b_a_RS_S_z [m s^-2]");
}

void EurocWriter::write_frame(std::int64_t stamp_ns, const std::uint8_t* left, const std::uint8_t* right,
                              int stride) {
  const int w = recording_.camera.width, h = recording_.camera.height;
  const std::string name = std::to_string(stamp_ns) + ".png";
  for (const auto& [pixels, cam] : {std::pair{left, "cam0"}, std::pair{right, "cam1"}}) {
    const cv::Mat image(h, w, CV_8UC1, const_cast<std::uint8_t*>(pixels), static_cast<std::size_t>(stride));
    const std::string path = mav0_ + "/" + cam + "/data/" + name;
    if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write");
  }
  cam0_csv_ << stamp_ns << ',' << name << '\n';
  cam1_csv_ << stamp_ns << ',' << name << '\n';
  ++frames_;
}

void EurocWriter::write_imu(std::int64_t stamp_ns, const Eigen::Vector3d& w, const Eigen::Vector3d& a) {
  imu_csv_ << stamp_ns << ',' << w.x() << ',' << w.y() << ',' << w.z() << ',' << a.x() << ',' << a.y() << ','
           << a.z() << '\n';
  ++imu_samples_;
}

void EurocWriter::write_ground_truth(std::int64_t stamp_ns, const Eigen::Isometry3d& T_WS,
                                     const Eigen::Vector3d& v_W) {
  const Eigen::Quaterniond q(T_WS.linear());
  const Eigen::Vector3d& p = T_WS.translation();
  truth_csv_ << stamp_ns << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ',' << q.x()
             << ',' << q.y() << ',' << q.z() << ',' << v_W.x() << ',' << v_W.y() << ',' << v_W.z()
             << ",nan,nan,nan,nan,nan,nan\n";
  ++ground_truth_;
}

void EurocWriter::flush() {
  for (std::ofstream* out : {&cam0_csv_, &cam1_csv_, &imu_csv_, &truth_csv_}) {
    out->flush();
    if (!*out) throw std::runtime_error(mav0_ + ": writing the recording failed (disk full?)");
  }
}

}  // namespace canopy::dataset
