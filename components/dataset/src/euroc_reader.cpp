#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "canopy/dataset/euroc.hpp"

namespace canopy::dataset {

namespace {

[[noreturn]] void fail(const std::string& file, std::size_t line, const std::string& what) {
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + what);
}

// The comma-separated rows of a CSV file without its '#' comment lines.
template <typename Row>
void for_each_row(const std::string& file, Row row) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  std::string text;
  for (std::size_t line = 1; std::getline(in, text); ++line) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.empty() || text[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream s(text);
    for (std::string field; std::getline(s, field, ',');) fields.push_back(field);
    row(fields, line);
  }
}

std::int64_t stamp(const std::string& field, const std::string& file, std::size_t line) {
  try {
    std::size_t used = 0;
    const long long v = std::stoll(field, &used);
    if (used == field.size()) return v;
  } catch (const std::exception&) {
  }
  fail(file, line, "'" + field + "' is not a timestamp in nanoseconds");
}

std::vector<double> values(const std::vector<std::string>& fields, std::size_t from, std::size_t count,
                           const std::string& file, std::size_t line) {
  if (fields.size() < from + count) {
    fail(file, line,
         "expected at least " + std::to_string(from + count) + " columns, found " +
             std::to_string(fields.size()));
  }
  std::vector<double> out;
  for (std::size_t i = from; i < from + count; ++i) {
    try {
      std::size_t used = 0;
      out.push_back(std::stod(fields[i], &used));
      while (used < fields[i].size() && std::isspace(static_cast<unsigned char>(fields[i][used]))) ++used;
      if (used != fields[i].size()) throw std::invalid_argument("trailing characters");
    } catch (const std::exception&) {
      fail(file, line, "column " + std::to_string(i + 1) + " ('" + fields[i] + "') is not a number");
    }
  }
  return out;
}

std::map<std::int64_t, std::string> images(const std::string& dir) {
  std::map<std::int64_t, std::string> by_stamp;
  const std::string file = dir + "/data.csv";
  for_each_row(file, [&](const std::vector<std::string>& f, std::size_t line) {
    if (f.size() < 2) fail(file, line, "expected 'timestamp,filename'");
    std::string name = f[1];
    while (!name.empty() && std::isspace(static_cast<unsigned char>(name.front()))) name.erase(name.begin());
    by_stamp[stamp(f[0], file, line)] = dir + "/data/" + name;
  });
  return by_stamp;
}

}  // namespace

EurocSequence read_euroc(const std::string& mav0_dir, const std::string& ground_truth_csv) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(mav0_dir)) {
    throw std::runtime_error(mav0_dir + ": not a folder (expected an EuRoC mav0/ with cam0, cam1, imu0)");
  }
  EurocSequence seq;
  seq.calibration = rig::read_euroc_calibration(mav0_dir);
  const auto left = images(mav0_dir + "/cam0"), right = images(mav0_dir + "/cam1");
  for (const auto& [t, path] : left) {
    const auto it = right.find(t);
    if (it == right.end()) {
      ++seq.unpaired_frames;
      continue;
    }
    seq.frames.push_back({t, path, it->second});
  }
  seq.unpaired_frames += static_cast<int>(right.size()) - static_cast<int>(seq.frames.size());

  const std::string imu_file = mav0_dir + "/imu0/data.csv";
  for_each_row(imu_file, [&](const std::vector<std::string>& f, std::size_t line) {
    const auto v = values(f, 1, 6, imu_file, line);
    const std::int64_t t = stamp(f[0], imu_file, line);
    if (!seq.imu.empty() && t <= seq.imu.back().stamp_ns) fail(imu_file, line, "timestamps must increase");
    seq.imu.push_back({t, Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5])});
  });

  std::string gt = ground_truth_csv;
  const std::string bundled = mav0_dir + "/state_groundtruth_estimate0/data.csv";
  if (gt.empty() && fs::exists(bundled)) gt = bundled;
  if (!gt.empty()) {
    for_each_row(gt, [&](const std::vector<std::string>& f, std::size_t line) {
      const auto v = values(f, 1, 16, gt, line);
      EurocGroundTruth g;
      g.stamp_ns = stamp(f[0], gt, line);
      g.position = Eigen::Vector3d(v[0], v[1], v[2]);
      g.orientation = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
      g.velocity = Eigen::Vector3d(v[7], v[8], v[9]);
      g.gyro_bias = Eigen::Vector3d(v[10], v[11], v[12]);
      g.accel_bias = Eigen::Vector3d(v[13], v[14], v[15]);
      seq.ground_truth.push_back(g);
    });
  }
  return seq;
}

std::vector<std::uint8_t> load_mono8(const std::string& path, int width, int height) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error(path + ": missing or not a readable image");
  if (image.cols != width || image.rows != height) {
    throw std::runtime_error(path + ": " + std::to_string(image.cols) + "×" + std::to_string(image.rows) +
                             ", the calibration says " + std::to_string(width) + "×" +
                             std::to_string(height));
  }
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height);
  for (int r = 0; r < height; ++r) std::copy(image.ptr(r), image.ptr(r) + width, pixels.data() + r * width);
  return pixels;
}

}  // namespace canopy::dataset
