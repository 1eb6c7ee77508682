#include "callback_times.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>

namespace canopy::detail {

namespace {
constexpr double kSmallest = 1e-7;  // [s], the lower edge of bin 0
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void CallbackTimes::record(const std::string& callback, double seconds, std::optional<double> cpu_seconds) {
  const std::lock_guard lock(mutex_);
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.callback == callback; });
  if (it == entries_.end()) {
    entries_.push_back(Entry{callback});
    it = entries_.end() - 1;
  }
  it->min_s = it->count == 0 ? seconds : std::min(it->min_s, seconds);
  ++it->count;
  it->total_s += seconds;
  it->max_s = std::max(it->max_s, seconds);
  if (cpu_seconds) it->cpu_s = it->cpu_s.value_or(0.0) + *cpu_seconds;
  const double position = std::log10(std::max(seconds, kSmallest) / kSmallest) * kBinsPerDecade;
  it->histogram[static_cast<std::size_t>(std::clamp(position, 0.0, kBins - 1.0))]++;
}

double CallbackTimes::median_s(const Entry& entry) {
  std::uint64_t seen = 0;
  for (int bin = 0; bin < kBins; ++bin) {
    seen += entry.histogram[static_cast<std::size_t>(bin)];
    if (2 * seen >= entry.count) {  // the bin's geometric centre
      return std::clamp(kSmallest * std::pow(10.0, (bin + 0.5) / kBinsPerDecade), entry.min_s, entry.max_s);
    }
  }
  return entry.max_s;
}

std::vector<CallbackTimeRow> CallbackTimes::rows() const {
  const std::lock_guard lock(mutex_);
  std::vector<CallbackTimeRow> out;
  for (const auto& e : entries_) {
    out.push_back({e.callback, e.count, e.count ? 1e3 * e.total_s / static_cast<double>(e.count) : 0.0,
                   1e3 * median_s(e), 1e3 * e.max_s, 1e3 * e.total_s,
                   e.cpu_s ? std::optional<double>(1e3 * *e.cpu_s) : std::nullopt});
  }
  return out;
}

}  // namespace canopy::detail
