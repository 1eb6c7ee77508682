// The one place a graph run's end is requested: by a component, a failure policy,
// a signal or a time limit. The first request's reason is the run's reason.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>

namespace canopy::detail {

enum class Ending { finished, failed, signalled };

class StopControl {
 public:
  void request(std::string reason, Ending ending) {
    {
      const std::lock_guard lock(mutex_);
      if (requested_) return;
      requested_ = true;
      reason_ = std::move(reason);
      ending_ = ending;
    }
    changed_.notify_all();
  }
  bool requested() const {
    const std::lock_guard lock(mutex_);
    return requested_;
  }
  // Sleeps up to `timeout`; returns true when a stop was requested meanwhile.
  template <class Rep, class Period>
  bool wait_for(std::chrono::duration<Rep, Period> timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return requested_; });
  }
  void wait() const {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return requested_; });
  }
  std::string reason() const {
    const std::lock_guard lock(mutex_);
    return reason_;
  }
  Ending ending() const {
    const std::lock_guard lock(mutex_);
    return ending_;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  bool requested_ = false;
  std::string reason_;
  Ending ending_ = Ending::finished;
};

}  // namespace canopy::detail
