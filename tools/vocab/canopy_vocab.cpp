// canopy-vocab: trains the place-recognition vocabulary (canopy/estimator/slam/vocabulary.hpp)
// on the VIO frontend's own ORB descriptors of stereo views that the simulator renders in
// forests no test flies, from seeded poses among their trunks, and optionally on real
// images (every 5th left image of a EuRoC mav0/ folder). The same arguments write the
// same bytes.
//   canopy-vocab --out FILE [--rig FILE] [--first-seed N] [--forests N] [--views N]
//                [--branching K] [--levels L] [--euroc MAV0_DIR]
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "canopy/sim/world.hpp"
#include "training_views.hpp"

namespace {

using canopy::estimator::slam::Descriptor;

struct Arguments {
  std::string out;
  std::string rig = "configs/rigs/forest_stereo.yaml";
  std::string euroc;                // a mav0/ folder, or none
  std::uint64_t first_seed = 9001;  // tests and experiments fly seeds far below
  int forests = 8, views = 40;
  canopy::estimator::slam::VocabularyOptions vocabulary;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "canopy-vocab: %s\nusage: canopy-vocab --out FILE [--rig FILE] [--first-seed N] [--forests N] "
               "[--views N] [--branching K] [--levels L] [--euroc MAV0_DIR]\n",
               problem.c_str());
  std::exit(2);
}

Arguments parse(int argc, char** argv) {
  Arguments a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage("'" + flag + "' needs a value");
    const std::string value = argv[++i];
    try {
      if (flag == "--out")
        a.out = value;
      else if (flag == "--rig")
        a.rig = value;
      else if (flag == "--euroc")
        a.euroc = value;
      else if (flag == "--first-seed")
        a.first_seed = std::stoull(value);
      else if (flag == "--forests")
        a.forests = std::stoi(value);
      else if (flag == "--views")
        a.views = std::stoi(value);
      else if (flag == "--branching")
        a.vocabulary.branching = std::stoi(value);
      else if (flag == "--levels")
        a.vocabulary.levels = std::stoi(value);
      else
        usage("unknown argument '" + flag + "'");
    } catch (const std::logic_error&) {
      usage("'" + flag + "' needs a number, got '" + value + "'");
    }
  }
  if (a.out.empty()) usage("--out FILE is required");
  if (a.forests < 1 || a.views < 1) usage("--forests and --views must be at least 1");
  std::string error;
  if (!a.vocabulary.IsValid(&error)) usage(error);
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Arguments args = parse(argc, argv);
  try {
    const canopy::vocab::ViewCamera camera(args.rig);
    std::vector<std::vector<Descriptor>> images;
    std::size_t descriptors = 0;
    for (int f = 0; f < args.forests; ++f) {
      canopy::sim::ForestOptions options;
      options.seed = args.first_seed + static_cast<std::uint64_t>(f);
      options.size_m = 60;
      const canopy::sim::World world(canopy::sim::generate_forest(options));
      std::mt19937_64 rng(options.seed);
      for (int v = 0; v < args.views; ++v) {
        auto image = camera.describe(world, canopy::vocab::free_pose(world.forest(), rng),
                                     options.seed * 1000 + static_cast<std::uint64_t>(v));
        descriptors += image.size();
        images.push_back(std::move(image));
      }
    }
    const std::size_t rendered = images.size();
    if (!args.euroc.empty()) {
      for (auto& image : canopy::vocab::describe_euroc(args.euroc, 5)) {
        descriptors += image.size();
        images.push_back(std::move(image));
      }
    }
    const auto vocabulary = canopy::estimator::slam::Vocabulary::train(images, args.vocabulary);
    vocabulary.save(args.out);
    std::fprintf(
        stderr,
        "canopy-vocab: %zu words from %zu descriptors of %zu views in %d forests and %zu EuRoC images → %s\n",
        vocabulary.size(), descriptors, rendered, args.forests, images.size() - rendered, args.out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "canopy-vocab: %s\n", e.what());
    return 1;
  }
  return 0;
}
