// Typed ports. An output port is a Publisher<T> handle; publishing hands one
// std::shared_ptr<const T> to every subscriber of the bound topic, without copying.
// Input ports are declared with Context::subscribe and options for their queue.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace canopy {

// What a full input queue does with the next message.
enum class QueuePolicy {
  drop_oldest,  // the oldest queued message is dropped (and counted): for sensor data
  block,        // the publisher waits for room (threaded executor); never drops data.
                // With the lockstep executor the queue grows instead: sim time cannot
                // advance before it drains, so the effect is the same.
};
std::string_view to_string(QueuePolicy policy);
std::optional<QueuePolicy> queue_policy_from_string(std::string_view text);

struct SubscribeOptions {
  std::size_t queue_depth = 10;  // > 0; the graph may override it per binding
  QueuePolicy policy = QueuePolicy::drop_oldest;
  bool required = true;  // an unbound required input is a graph validation error
  std::string description;
};

namespace detail {

// The framework's side of an output port; components hold it through Publisher<T>.
class OutputPort {
 public:
  virtual ~OutputPort() = default;
  virtual void publish(std::shared_ptr<const void> message) = 0;
  virtual bool bound() const = 0;
  virtual bool has_subscribers() const = 0;
};

}  // namespace detail

template <class T>
class Publisher {
 public:
  Publisher() = default;
  // Does NOT take ownership: the port is owned by the component's Context.
  explicit Publisher(detail::OutputPort* port) : port_(port) {}

  // Zero-copy: every subscriber receives this very pointer.
  void publish(std::shared_ptr<const T> message) const {
    if (port_ == nullptr) throw std::logic_error("publish on a default-constructed Publisher");
    port_->publish(std::shared_ptr<const void>(std::move(message)));
  }
  void publish(T message) const { publish(std::make_shared<const T>(std::move(message))); }

  // False when the graph bound no topic to this port (publishing is then a no-op).
  bool bound() const { return port_ != nullptr && port_->bound(); }
  // True when someone receives what is published (a component or the DDS bridge):
  // lets a producer skip expensive work nobody would see.
  bool has_subscribers() const { return port_ != nullptr && port_->has_subscribers(); }

 private:
  detail::OutputPort* port_ = nullptr;
};

}  // namespace canopy
