// In-process topics. Publishing hands the same std::shared_ptr<const void> to every
// subscriber's InputQueue: no copy, whatever the payload size. Every message gets a
// bus-wide sequence number, so a component with several inputs handles messages in
// publication order, and the lockstep executor's order is reproducible.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "canopy/ports.hpp"
#include "canopy/time.hpp"

namespace canopy::detail {

using WallClock = std::chrono::steady_clock;

struct Envelope {
  std::shared_ptr<const void> message;
  std::uint64_t sequence = 0;
  Time published_at;                     // graph clock
  WallClock::time_point published_wall;  // for queue latency
};

struct QueueStats {
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;
  std::size_t max_queued = 0;
  double latency_sum_us = 0;
  double latency_max_us = 0;
};

// One subscriber's queue on one topic.
class InputQueue {
 public:
  // `grow_when_full`: the lockstep executor's reading of `block` (see QueuePolicy).
  InputQueue(std::string topic, std::size_t depth, QueuePolicy policy, bool grow_when_full);

  // Called (outside the queue's lock) after each push, to wake the consumer.
  void set_notify(std::function<void()> notify) { notify_ = std::move(notify); }

  void push(Envelope envelope);
  bool pop(Envelope& out);
  // Sequence of the oldest queued message, or UINT64_MAX when empty.
  std::uint64_t front_sequence() const;
  // The graph is stopping: blocked publishers are woken and a full `block` queue grows
  // from now on, so what is published before the queues close is still delivered.
  void stop_blocking();
  // Wakes blocked publishers; later pushes are dropped (the graph has stopped).
  void close();
  void record_latency(double microseconds);

  const std::string& topic() const { return topic_; }
  QueueStats stats() const;

 private:
  const std::string topic_;
  const std::size_t depth_;
  const QueuePolicy policy_;
  const bool grow_when_full_;
  bool growing_ = false;  // since stop_blocking(): a full `block` queue grows
  std::function<void()> notify_;
  mutable std::mutex mutex_;
  std::condition_variable room_;
  std::deque<Envelope> queue_;
  bool closed_ = false;
  QueueStats stats_;
};

class Topic {
 public:
  Topic(std::string name, std::string type, std::atomic<std::uint64_t>* sequence);

  void attach(InputQueue* queue);
  void publish(const std::shared_ptr<const void>& message, Time now);

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  std::uint64_t published() const { return published_.load(); }
  // Publication rate over the wall time between the first and last message.
  double rate_hz() const;
  std::vector<const InputQueue*> subscribers() const;

 private:
  const std::string name_;
  const std::string type_;
  std::atomic<std::uint64_t>* sequence_;
  mutable std::mutex mutex_;
  std::vector<InputQueue*> subscribers_;
  std::atomic<std::uint64_t> published_{0};
  WallClock::time_point first_wall_{};
  WallClock::time_point last_wall_{};
};

class Bus {
 public:
  // The topic `name`, created on first use. The graph builder has checked types.
  Topic& topic(const std::string& name, const std::string& type);
  std::vector<const Topic*> topics() const;
  std::uint64_t next_sequence() { return sequence_.fetch_add(1); }

 private:
  std::atomic<std::uint64_t> sequence_{0};
  std::map<std::string, std::unique_ptr<Topic>> topics_;
};

}  // namespace canopy::detail
