// The timers an executor fires: every timer each component declared, with its next
// due time on the graph clock. Ties fire in declaration order, so the order is
// reproducible. Not thread-safe: the threaded executor guards it with its own lock.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "canopy/time.hpp"
#include "component_runtime.hpp"

namespace canopy::detail {

class TimerSchedule {
 public:
  struct Entry {
    Time due;
    std::size_t order;
    ComponentRuntime* runtime;
    std::size_t index;  // into the runtime's declared timers
    std::uint64_t generation;
    Duration period;
    std::string name;
    // Set while a firing waits to run (the threaded executor skips firings a busy component has not caught up
    // with).
    std::shared_ptr<std::atomic<bool>> pending;
  };

  // The runtime's timers, first due at now + period; replaces any it had (after a restart).
  void schedule(ComponentRuntime& runtime, Time now) {
    std::erase_if(entries_, [&](const Entry& e) { return e.runtime == &runtime; });
    const auto& timers = runtime.declared().timers;
    for (std::size_t i = 0; i < timers.size(); ++i) {
      entries_.push_back({now + timers[i].period, next_order_++, &runtime, i, runtime.generation(),
                          timers[i].period, timers[i].name, std::make_shared<std::atomic<bool>>(false)});
    }
  }

  // The earliest entry due no later than `limit`, or nullptr.
  Entry* earliest(Time limit = Time{INT64_MAX}) {
    Entry* best = nullptr;
    for (auto& e : entries_) {
      if (e.due > limit) continue;
      if (best == nullptr || e.due < best->due || (e.due == best->due && e.order < best->order)) best = &e;
    }
    return best;
  }

  bool empty() const { return entries_.empty(); }

 private:
  std::vector<Entry> entries_;
  std::size_t next_order_ = 0;
};

}  // namespace canopy::detail
