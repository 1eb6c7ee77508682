// `canopy bench transport`: latency (publish call to subscriber callback) and
// throughput of the in-process topic hand-off, for several payload sizes and
// subscriber counts, under both executors: `threaded` (the hop crosses threads, so
// it includes waking the subscriber's thread) and `lockstep` (same thread: the
// hand-off alone). Prints one JSON object per case.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

namespace canopy::detail {

struct TransportBenchOptions {
  std::vector<std::size_t> payload_bytes = {64, 1 << 20};
  std::vector<int> subscriber_counts = {1, 3};
  int latency_messages = 2000;  // paced, one every `latency_period_us`
  int latency_period_us = 500;
  int throughput_messages = 20000;  // back to back, lossless queues
};

void run_transport_bench(const TransportBenchOptions& options, std::ostream& out);

}  // namespace canopy::detail
