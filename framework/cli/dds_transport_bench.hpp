// The DDS rows of `canopy bench transport`: sensor_msgs/Image samples of a given
// payload between two participants of this process over Fast DDS shared memory
// (dds_shm) or UDP on loopback (dds_udp), intraprocess shortcuts disabled so the
// samples really cross the transport. Same JSON lines as the in-process rows.
#pragma once

#include <cstddef>
#include <ostream>
#include <vector>

namespace canopy::detail {

struct DdsTransportBenchOptions {
  std::vector<std::size_t> payload_bytes = {64, 1 << 20};
  int latency_messages = 500;
  int throughput_messages = 200;
};

// Call before any other Fast DDS use in the process (it changes library settings).
void run_dds_transport_bench(const DdsTransportBenchOptions& options, std::ostream& out);

}  // namespace canopy::detail
