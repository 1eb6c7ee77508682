#include "canopy/recorder/tum_trajectory.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace canopy::recorder {

std::string tum_line(const PoseSample& s) {
  const Eigen::Quaterniond q = s.orientation.normalized();
  char line[192];
  std::snprintf(line, sizeof line, "%.9f %.6f %.6f %.6f %.9f %.9f %.9f %.9f\n", s.t, s.position.x(),
                s.position.y(), s.position.z(), q.x(), q.y(), q.z(), q.w());
  return line;
}

void write_tum(const std::string& path, const std::vector<PoseSample>& samples) {
  std::ofstream out(path);
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& s : samples) out << tum_line(s);
  out.flush();
  if (!out.good()) throw std::runtime_error("cannot write the trajectory '" + path + "'");
}

}  // namespace canopy::recorder
