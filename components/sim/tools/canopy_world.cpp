// canopy-world: generates a forest from parameters and writes what a person (and
// the evaluation tools) look at: trees.csv, world.ply, an overhead PNG, and the
// stereo pair + depth that the drone's cameras would see from a given pose.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "canopy/sim/forest.hpp"
#include "canopy/sim/stereo_camera.hpp"
#include "canopy/sim/world.hpp"

namespace {

const char* kUsage =
    "usage: canopy-world --out DIR [--trees-per-hectare N] [--size M] [--seed S] [--min-spacing M]\n"
    "                    [--pose X,Y,Z,YAW_DEG]\n"
    "writes DIR/trees.csv, DIR/world.ply, DIR/overhead.png and, from the pose (default: the start,\n"
    "1.5 m up, looking along +x), DIR/left.png, DIR/right.png, DIR/depth.png (8-bit, 0-20 m)\n";

double number(const std::string& option, const std::string& value) {
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if (end == value.c_str() || *end != '\0')
    throw std::invalid_argument(option + " expects a number, got '" + value + "'");
  return v;
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error("cannot write " + path.string());
}

cv::Mat overhead(const canopy::sim::Forest& forest, double pixels_per_m) {
  const int side = static_cast<int>(forest.options.size_m * pixels_per_m);
  cv::Mat image(side, side, CV_8UC3, cv::Scalar(70, 110, 90));
  const double half = forest.options.size_m / 2;
  auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>((x + half) * pixels_per_m),
                     static_cast<int>((half - y) * pixels_per_m));
  };
  for (const auto& t : forest.trees) {
    cv::circle(image, pixel(t.x, t.y), std::max(2, static_cast<int>(t.radius * pixels_per_m * 3)),
               cv::Scalar(20, 50, 90), cv::FILLED, cv::LINE_AA);
  }
  cv::circle(image, pixel(forest.options.start_x_m, forest.options.start_y_m),
             static_cast<int>(forest.options.clear_radius_m * pixels_per_m), cv::Scalar(240, 240, 240), 2,
             cv::LINE_AA);
  return image;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    canopy::sim::ForestOptions options;
    std::string out_dir;
    double px = options.start_x_m, py = options.start_y_m, pz = 1.5, yaw_deg = 0;
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      if (arg == "--help") {
        std::cout << kUsage;
        return 0;
      }
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      const std::string value = argv[++i];
      if (arg == "--out") {
        out_dir = value;
      } else if (arg == "--trees-per-hectare") {
        options.trees_per_hectare = number(arg, value);
      } else if (arg == "--size") {
        options.size_m = number(arg, value);
      } else if (arg == "--seed") {
        options.seed = static_cast<std::uint64_t>(number(arg, value));
      } else if (arg == "--min-spacing") {
        options.min_spacing_m = number(arg, value);
      } else if (arg == "--pose") {
        std::stringstream parts(value);
        std::string p;
        std::vector<double> v;
        while (std::getline(parts, p, ',')) v.push_back(number(arg, p));
        if (v.size() != 4) throw std::invalid_argument("--pose expects X,Y,Z,YAW_DEG");
        px = v[0], py = v[1], pz = v[2], yaw_deg = v[3];
      } else {
        throw std::invalid_argument("unknown option '" + arg + "'");
      }
    }
    if (out_dir.empty()) throw std::invalid_argument("--out DIR is required");
    std::filesystem::create_directories(out_dir);
    const std::filesystem::path dir(out_dir);
    const canopy::sim::World world(canopy::sim::generate_forest(options));
    const auto& forest = world.forest();
    write_text(dir / "trees.csv", canopy::sim::trees_csv(forest));
    write_text(dir / "world.ply", canopy::sim::world_ply(forest));
    write_png(dir / "overhead.png", overhead(forest, 8.0));

    Eigen::Isometry3d T_WS = Eigen::Isometry3d::Identity();
    T_WS.linear() = Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_WS.translation() = Eigen::Vector3d(px, py, pz);
    const canopy::sim::StereoRig rig;
    const auto images = canopy::sim::render_stereo(world, rig, T_WS, {}, 1);
    const int w = rig.camera.width, h = rig.camera.height;
    write_png(dir / "left.png", cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(images.left.data())));
    write_png(dir / "right.png", cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(images.right.data())));
    cv::Mat depth(h, w, CV_8UC1);
    for (int i = 0; i < w * h; ++i) {
      const float z = images.depth[static_cast<std::size_t>(i)];
      depth.data[i] =
          !std::isfinite(z) ? 0 : static_cast<std::uint8_t>(std::clamp(255.0 - z / 20.0 * 255.0, 1.0, 255.0));
    }
    write_png(dir / "depth.png", depth);
    std::cout << forest.trees.size() << " trees (" << forest.trees_per_hectare()
              << " per hectare) written to " << out_dir << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "canopy-world: " << e.what() << '\n' << kUsage;
    return 2;
  }
}
