// Connects in-process topics to DDS. For every bridged topic the graph builder
// chose (publisher and subscribers in different processes, or listed under
// dds.export): an outgoing bridge subscribes to the in-process topic like any
// component and writes each message (the in-process object itself, no copy) to
// rt/<topic>; an incoming bridge takes DDS samples, validates them and publishes
// them in-process. Undecodable and invalid samples are dropped, counted and logged at a
// bounded rate (SampleTaker).
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "graph_builder.hpp"

namespace canopy::detail {

struct BridgeStats {
  std::string topic;
  bool outgoing = false;
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t rejected = 0;  // incoming: undecodable or invalid; outgoing: not written
};

class DdsBridge {
 public:
  // Throws std::runtime_error when DDS cannot be set up.
  DdsBridge(BuiltGraph& graph, const std::string& process_name);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  // The clock the bridge stamps incoming messages' publish times with.
  void set_clock(std::function<Time()> now) { now_ = std::move(now); }
  std::vector<BridgeStats> stats() const;

 private:
  struct Outgoing;
  struct Incoming;
  void write_loop();

  std::unique_ptr<DdsParticipant> participant_;
  std::vector<std::unique_ptr<Outgoing>> outgoing_;
  std::vector<std::unique_ptr<Incoming>> incoming_;
  std::function<Time()> now_ = [] { return Time{}; };
  std::mutex mutex_;
  std::condition_variable work_;
  bool stopping_ = false;
  bool pending_ = false;
  std::thread writer_;
};

}  // namespace canopy::detail
