#include "topic.hpp"

#include <algorithm>
#include <limits>

namespace canopy::detail {

InputQueue::InputQueue(std::string topic, std::size_t depth, QueuePolicy policy, bool grow_when_full)
    : topic_(std::move(topic)), depth_(depth), policy_(policy), grow_when_full_(grow_when_full) {}

void InputQueue::push(Envelope envelope) {
  {
    std::unique_lock lock(mutex_);
    if (queue_.size() >= depth_ && !closed_) {
      if (policy_ == QueuePolicy::drop_oldest) {
        queue_.pop_front();
        ++stats_.dropped;
      } else if (!grow_when_full_) {
        room_.wait(lock, [&] { return queue_.size() < depth_ || closed_ || growing_; });
      }
    }
    if (closed_) {
      ++stats_.dropped;
      return;
    }
    queue_.push_back(std::move(envelope));
    stats_.max_queued = std::max(stats_.max_queued, queue_.size());
  }
  if (notify_) notify_();
}

bool InputQueue::pop(Envelope& out) {
  {
    const std::lock_guard lock(mutex_);
    if (queue_.empty()) return false;
    out = std::move(queue_.front());
    queue_.pop_front();
    ++stats_.delivered;
  }
  room_.notify_one();
  return true;
}

std::uint64_t InputQueue::front_sequence() const {
  const std::lock_guard lock(mutex_);
  return queue_.empty() ? std::numeric_limits<std::uint64_t>::max() : queue_.front().sequence;
}

void InputQueue::stop_blocking() {
  {
    const std::lock_guard lock(mutex_);
    growing_ = true;
  }
  room_.notify_all();
}

void InputQueue::close() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  room_.notify_all();
}

void InputQueue::record_latency(double microseconds) {
  const std::lock_guard lock(mutex_);
  stats_.latency_sum_us += microseconds;
  stats_.latency_max_us = std::max(stats_.latency_max_us, microseconds);
}

QueueStats InputQueue::stats() const {
  const std::lock_guard lock(mutex_);
  return stats_;
}

Topic::Topic(std::string name, std::string type, std::atomic<std::uint64_t>* sequence)
    : name_(std::move(name)), type_(std::move(type)), sequence_(sequence) {}

void Topic::attach(InputQueue* queue) {
  const std::lock_guard lock(mutex_);
  subscribers_.push_back(queue);
}

void Topic::publish(const std::shared_ptr<const void>& message, Time now) {
  const auto wall = WallClock::now();
  std::vector<InputQueue*> subscribers;
  {
    const std::lock_guard lock(mutex_);
    if (published_.fetch_add(1) == 0) first_wall_ = wall;
    last_wall_ = wall;
    subscribers = subscribers_;
  }
  const std::uint64_t sequence = sequence_->fetch_add(1);
  for (InputQueue* queue : subscribers) {
    queue->push(Envelope{message, sequence, now, wall});
  }
}

double Topic::rate_hz() const {
  const std::lock_guard lock(mutex_);
  const double span = std::chrono::duration<double>(last_wall_ - first_wall_).count();
  const auto n = published_.load();
  return (n > 1 && span > 0) ? static_cast<double>(n - 1) / span : 0.0;
}

std::vector<const InputQueue*> Topic::subscribers() const {
  const std::lock_guard lock(mutex_);
  return {subscribers_.begin(), subscribers_.end()};
}

Topic& Bus::topic(const std::string& name, const std::string& type) {
  auto& slot = topics_[name];
  if (!slot) slot = std::make_unique<Topic>(name, type, &sequence_);
  return *slot;
}

std::vector<const Topic*> Bus::topics() const {
  std::vector<const Topic*> out;
  for (const auto& [name, topic] : topics_) out.push_back(topic.get());
  return out;
}

}  // namespace canopy::detail
