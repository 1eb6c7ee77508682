// Closed-loop benchmark (JSON lines): seeded missions through the simulated forest
// (378 trees/ha) with ground-truth estimator and depth, submapper.octomap, planner.ompl
// and mpc.linear — launch/forest_goals.yaml with a seed and goals per mission, each
// goal 30–40 m from the previous one and clear of trunks. Per mission a "closed_loop_mission" line, then
// the "closed_loop_goals" summary: collisions, goals reached, speed (from the
// simulator's ground truth).
//   closed_loop_bench [MISSIONS] [GOALS]      defaults: 10 missions of 5 goals
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bench_statistics.hpp"
#include "canopy/sim/forest.hpp"

namespace {

struct Mission {
  int seed = 0;
  int goals_total = 0, goals_reached = 0, collisions = 0;
  bool completed = false;
  double sim_s = 0, wall_s = 0, distance_m = 0, speed_max = 0;
  std::vector<double> speeds;
};

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Goals 30–40 m apart, inside the forest's ±50 m and at least 1.5 m from every trunk
// (the forest is the simulator's: the default options with this seed).
std::string waypoints(int seed, int goals) {
  canopy::sim::ForestOptions forest_options;
  forest_options.seed = static_cast<std::uint64_t>(seed);
  const canopy::sim::Forest forest = canopy::sim::generate_forest(forest_options);
  auto clear = [&](double x, double y) {
    return std::all_of(forest.trees.begin(), forest.trees.end(), [&](const canopy::sim::Tree& t) {
      return std::hypot(t.x - x, t.y - y) >= t.radius + 1.5;
    });
  };
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::uniform_real_distribution<double> step(30, 40), heading(-std::numbers::pi, std::numbers::pi);
  double x = 0, y = 0;
  std::ostringstream list;
  list << "[";
  for (int g = 0; g < goals;) {
    const double d = step(rng), h = heading(rng);
    const double nx = x + d * std::cos(h), ny = y + d * std::sin(h);
    if (std::abs(nx) > 50 || std::abs(ny) > 50 || !clear(nx, ny)) continue;
    x = nx;
    y = ny;
    list << (g++ ? ", " : "") << x << ", " << y << ", 1.5";
  }
  list << "]";
  return list.str();
}

Mission fly(int seed, int goals, const std::string& dir) {
  Mission m;
  m.seed = seed;
  m.goals_total = goals;
  const std::string truth = dir + "/truth_" + std::to_string(seed) + ".txt";
  const std::string graph = dir + "/mission_" + std::to_string(seed) + ".yaml";
  std::ofstream(graph) << read_file(CANOPY_SOURCE_DIR "/launch/forest_goals.yaml")
                       << "  log: {type: test.truth_log, params: {path: " << truth
                       << "}, inputs: {in: /sim/truth}}\n";
  const std::string command =
      std::string(CANOPY_BINARY) + " run " + graph + " --plugin-path " CANOPY_TEST_PLUGIN_DIR +
      " --set sim.rig=" CANOPY_SOURCE_DIR "/configs/rigs/forest_stereo.yaml --set sim.duration_s=" +
      std::to_string(120 * goals) + " --set sim.forest.seed=" + std::to_string(seed) +
      " --set planner.seed=" + std::to_string(seed) + " --set 'mission.waypoints=" + waypoints(seed, goals) +
      "' 2>&1";
  const auto began = std::chrono::steady_clock::now();
  std::string output;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
    pclose(pipe);
  }
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  const std::regex reached("mission: goal [0-9]+ reached"), contact("contact with");
  m.goals_reached =
      static_cast<int>(std::distance(std::sregex_iterator(output.begin(), output.end(), reached), {}));
  m.collisions =
      static_cast<int>(std::distance(std::sregex_iterator(output.begin(), output.end(), contact), {}));
  m.completed = output.find("mission completed") != std::string::npos;
  std::smatch summary;  // the end of a mission says how many it reached, the last one included
  if (std::regex_search(output, summary,
                        std::regex("mission (completed|failed): ([0-9]+) of [0-9]+ goals reached")))
    m.goals_reached = std::stoi(summary[2]);
  std::istringstream lines(read_file(truth));
  std::string line;
  double t0 = -1, tp = 0, xp = 0, yp = 0, zp = 0;
  while (std::getline(lines, line)) {
    double t, x, y, z;
    if (std::sscanf(line.c_str(), "%lf %lf %lf %lf", &t, &x, &y, &z) != 4) continue;
    if (t0 < 0) {
      t0 = t;
    } else if (t > tp) {
      const double step = std::sqrt((x - xp) * (x - xp) + (y - yp) * (y - yp) + (z - zp) * (z - zp));
      m.distance_m += step;
      m.speeds.push_back(step / (t - tp));
      m.speed_max = std::max(m.speed_max, m.speeds.back());
    }
    tp = t;
    xp = x;
    yp = y;
    zp = z;
  }
  m.sim_s = t0 < 0 ? 0 : tp - t0;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const int missions = argc > 1 ? std::atoi(argv[1]) : 10;
  const int goals = argc > 2 ? std::atoi(argv[2]) : 5;
  char dir_template[] = "/tmp/canopy_closed_loop_XXXXXX";
  const std::string dir = mkdtemp(dir_template);
  int collisions = 0, reached = 0, completed = 0;
  double speed_max = 0, distance = 0, sim = 0, wall = 0;
  std::vector<double> all_speeds;
  for (int seed = 1; seed <= missions; ++seed) {
    const Mission m = fly(seed, goals, dir);
    double mean = 0;
    for (const double v : m.speeds) mean += v;
    mean = m.speeds.empty() ? 0 : mean / m.speeds.size();
    std::printf(
        "{\"bench\":\"closed_loop_mission\",\"seed\":%d,\"completed\":%s,\"collisions\":%d,\"goals_reached\":"
        "%d,"
        "\"goals_total\":%d,\"distance_m\":%.1f,\"sim_s\":%.1f,\"wall_s\":%.1f,\"speed_max\":%.2f,\"speed_"
        "mean\":%.2f}\n",
        m.seed, m.completed ? "true" : "false", m.collisions, m.goals_reached, m.goals_total, m.distance_m,
        m.sim_s, m.wall_s, m.speed_max, mean);
    std::fflush(stdout);
    collisions += m.collisions;
    reached += m.goals_reached;
    completed += m.completed;
    speed_max = std::max(speed_max, m.speed_max);
    distance += m.distance_m;
    sim += m.sim_s;
    wall += m.wall_s;
    all_speeds.insert(all_speeds.end(), m.speeds.begin(), m.speeds.end());
  }
  std::printf(
      "{\"bench\":\"closed_loop_goals\",\"missions\":%d,\"completed\":%d,\"collisions\":%d,\"goals_reached\":"
      "%d,"
      "\"goals_total\":%d,\"speed_max\":%.2f,\"speed_mean\":%.2f,\"speed_p50\":%.2f,\"distance_m\":%.1f,"
      "\"sim_s\":%.1f,\"wall_s\":%.1f}\n",
      missions, completed, collisions, reached, missions * goals, speed_max, sim > 0 ? distance / sim : 0.0,
      canopy::bench::percentile(all_speeds, 0.5), distance, sim, wall);
}
