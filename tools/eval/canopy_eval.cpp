// canopy-eval: evaluation of runs.
//   canopy-eval ate --ref FILE --est FILE --format tum|euroc|kitti [--align se3|sim3|none]
//                   [--max-dt S] [--json]
// Absolute trajectory (position) error like evo's `evo_ape`: timestamp association
// (nearest within max-dt, default 0.01 s), Umeyama alignment (default SE(3)); prints
// rmse, mean, median, max and n (one JSON object with --json).
//   canopy-eval mesh --ref world.ply --rec map.ply [--spacing M] [--region XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX]
//   [--json]
// Reconstruction accuracy (RMSE of its vertices to the reference surface) and
// completeness (reference surface within 0.2 m and 0.5 m of a reconstructed point).
#include <array>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "canopy/eval/mesh.hpp"
#include "canopy/eval/trajectory.hpp"

namespace {

// A subcommand's flags: `--name VALUE` for the names in `valued`, bare `--name` for `switches`.
struct Flags {
  std::map<std::string, std::string> values;
  std::set<std::string> switches;
  std::string get(const std::string& name, const std::string& otherwise) const {
    const auto it = values.find(name);
    return it == values.end() ? otherwise : it->second;
  }
};

Flags parse_flags(const std::string& command, const std::vector<std::string>& args,
                  const std::set<std::string>& valued, const std::set<std::string>& switches) {
  Flags flags;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (valued.contains(args[i])) {
      if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + " needs a value");
      flags.values[args[i]] = args[i + 1];
      ++i;
    } else if (switches.contains(args[i])) {
      flags.switches.insert(args[i]);
    } else {
      throw std::invalid_argument(command + ": unknown argument '" + args[i] + "' (see canopy-eval --help)");
    }
  }
  return flags;
}

int ate(const std::vector<std::string>& args) {
  const Flags flags =
      parse_flags("ate", args, {"--ref", "--est", "--format", "--align", "--max-dt"}, {"--json"});
  const std::string ref = flags.get("--ref", ""), est = flags.get("--est", ""),
                    format = flags.get("--format", "tum"), align = flags.get("--align", "se3");
  const double max_dt = std::stod(flags.get("--max-dt", "0.01"));
  const bool json = flags.switches.contains("--json");
  if (ref.empty() || est.empty()) throw std::invalid_argument("ate needs --ref FILE and --est FILE");
  const auto f = canopy::eval::parse_format(format);
  const auto s = canopy::eval::absolute_position_error(canopy::eval::read_trajectory(ref, f),
                                                       canopy::eval::read_trajectory(est, f),
                                                       canopy::eval::parse_alignment(align), max_dt);
  if (json) {
    std::printf("{\"rmse\":%.9g,\"mean\":%.9g,\"median\":%.9g,\"max\":%.9g,\"n\":%zu}\n", s.rmse, s.mean,
                s.median, s.max, s.n);
  } else {
    std::printf(
        "APE (translation, %s alignment), %zu pairs\n  rmse   %.6f m\n  mean   %.6f m\n  median %.6f m\n"
        "  max    %.6f m\n",
        align.c_str(), s.n, s.rmse, s.mean, s.median, s.max);
  }
  return 0;
}

// "xmin,ymin,zmin,xmax,ymax,zmax" [m]; empty: everywhere.
canopy::eval::Box parse_region(const std::string& text) {
  canopy::eval::Box box;
  if (text.empty()) return box;
  std::array<double, 6> v{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                  &tail) != 6 ||
      !(v[0] < v[3] && v[1] < v[4] && v[2] < v[5])) {
    throw std::invalid_argument("--region expects xmin,ymin,zmin,xmax,ymax,zmax with each min < max, got '" +
                                text + "'");
  }
  box.min = {v[0], v[1], v[2]};
  box.max = {v[3], v[4], v[5]};
  return box;
}

int mesh(const std::vector<std::string>& args) {
  const Flags flags = parse_flags("mesh", args, {"--ref", "--rec", "--spacing", "--region"}, {"--json"});
  const std::string ref = flags.get("--ref", ""), rec = flags.get("--rec", "");
  const double spacing = std::stod(flags.get("--spacing", "0.05"));
  const bool json = flags.switches.contains("--json");
  if (ref.empty() || rec.empty()) throw std::invalid_argument("mesh needs --ref FILE and --rec FILE");
  if (!(spacing > 0)) throw std::invalid_argument("--spacing must be > 0");
  const canopy::eval::Box region = parse_region(flags.get("--region", ""));
  const auto q =
      canopy::eval::mesh_quality(canopy::eval::read_ply(ref), canopy::eval::read_ply(rec), spacing, region);
  if (json) {
    std::printf(
        "{\"rmse\":%.6g,\"completeness_0.2\":%.6g,\"completeness_0.5\":%.6g,\"reference_samples\":%zu,"
        "\"reconstruction_points\":%zu}\n",
        q.accuracy_rmse_m, q.completeness_0_2, q.completeness_0_5, q.reference_samples,
        q.reconstruction_points);
  } else {
    std::printf(
        "accuracy (RMSE to the reference) %.4f m\ncompleteness within 0.2 m %.4f, within 0.5 m %.4f\n",
        q.accuracy_rmse_m, q.completeness_0_2, q.completeness_0_5);
  }
  return 0;
}

constexpr const char* kUsage =
    "usage: canopy-eval ate --ref FILE --est FILE --format tum|euroc|kitti [--align se3|sim3|none] "
    "[--max-dt S] [--json]\n"
    "       canopy-eval mesh --ref REFERENCE.ply --rec RECONSTRUCTION.ply [--spacing M]\n"
    "                        [--region XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX] [--json]\n";

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
      std::printf("%s", kUsage);
      return args.empty() ? 2 : 0;
    }
    if (args[0] == "ate") return ate({args.begin() + 1, args.end()});
    if (args[0] == "mesh") return mesh({args.begin() + 1, args.end()});
    throw std::invalid_argument("unknown command '" + args[0] + "' (available: ate, mesh)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canopy-eval: %s\n", e.what());
    return 2;
  }
}
