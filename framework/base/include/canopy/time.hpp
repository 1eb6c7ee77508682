// Time in Canopy: signed 64-bit nanoseconds, on the graph's clock (system or sim).
// `Time` is a point on that clock and `Duration` a span; sim time starts at 0.
#pragma once

#include <chrono>
#include <compare>
#include <cstdint>
#include <string>

namespace canopy {

using Duration = std::chrono::nanoseconds;

struct Time {
  std::int64_t ns = 0;

  static constexpr Time from_seconds(double s) { return Time{static_cast<std::int64_t>(s * 1e9)}; }
  constexpr double seconds() const { return static_cast<double>(ns) * 1e-9; }

  friend constexpr auto operator<=>(Time, Time) = default;
  friend constexpr Time operator+(Time t, Duration d) { return Time{t.ns + d.count()}; }
  friend constexpr Time operator-(Time t, Duration d) { return Time{t.ns - d.count()}; }
  friend constexpr Duration operator-(Time a, Time b) { return Duration{a.ns - b.ns}; }
};

// "12.345678901s": seconds with nanosecond digits, for logs and error messages.
std::string to_string(Time t);

constexpr Duration seconds_to_duration(double s) { return Duration{static_cast<std::int64_t>(s * 1e9)}; }

// The period of a rate > 0, to the nearest nanosecond.
constexpr Duration period_of_rate(double rate_hz) {
  return Duration{static_cast<std::int64_t>(1e9 / rate_hz + 0.5)};
}

}  // namespace canopy
