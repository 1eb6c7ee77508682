#include "executor.hpp"

namespace canopy::detail {

void deliver_queued(BuiltGraph& graph, WallClock::time_point deadline) {
  for (bool progressed = true; progressed && WallClock::now() < deadline;) {
    progressed = false;
    for (auto& runtime : graph.components) {
      if (runtime->run_one()) progressed = true;
    }
  }
}

}  // namespace canopy::detail
