#include "transport_bench.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>

#include "bench_statistics.hpp"
#include "canopy/component.hpp"
#include "graph_builder.hpp"
#include "host.hpp"

namespace canopy::detail {

using bench::percentile;
using bench::steady_ns;

namespace {

struct BenchPayload {
  std::int64_t sent_ns = 0;  // steady clock, set just before publishing
  std::vector<std::uint8_t> bytes;
};

// Shared by the bench's components and the harness (one case runs at a time).
struct BenchRecord {
  std::mutex mutex;
  std::vector<double> latencies_us;
  std::atomic<int> received{0};
  std::int64_t first_sent_ns = 0;
  std::atomic<std::int64_t> last_received_ns{0};
};
BenchRecord* g_record = nullptr;

class BenchSource final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    bytes_ = ctx.param<std::int64_t>("bytes", 64, "payload size", Bounds::at_least(1));
    count_ = ctx.param<std::int64_t>("count", 100, "messages", Bounds::at_least(1));
    burst_ = ctx.param<bool>("burst", false, "publish all at once (throughput) instead of paced");
    subscribers_ = ctx.param<std::int64_t>("subscribers", 1, "subscriber count", Bounds::at_least(1));
    const auto period_us = ctx.param<std::int64_t>("period_us", 500, "pacing", Bounds::at_least(1));
    out_ = ctx.publisher<BenchPayload>("out");
    const Duration period = std::chrono::microseconds(period_us);
    if (ctx.owns_clock()) {
      ctx.drive_clock([this, period](Time now) {
        tick();
        return now + period;
      });
    } else {
      ctx.timer("tick", period, [this] { tick(); });
    }
  }

 private:
  void tick() {
    if (sent_ < count_ && burst_) {
      auto shared = std::make_shared<const BenchPayload>(
          BenchPayload{0, std::vector<std::uint8_t>(static_cast<std::size_t>(bytes_), 0x5a)});
      g_record->first_sent_ns = steady_ns();
      for (; sent_ < count_; ++sent_) out_.publish(shared);  // zero-copy: one payload, many hand-offs
    } else if (sent_ < count_) {
      auto message = std::make_shared<BenchPayload>();
      message->bytes.assign(static_cast<std::size_t>(bytes_), 0x5a);
      message->sent_ns = steady_ns();
      out_.publish(std::shared_ptr<const BenchPayload>(std::move(message)));
      ++sent_;
    } else if (g_record->received.load() >= count_ * subscribers_) {
      ctx_->request_stop("bench case done");
    }
  }

  Context* ctx_ = nullptr;
  std::int64_t bytes_ = 64, count_ = 100, subscribers_ = 1, sent_ = 0;
  bool burst_ = false;
  Publisher<BenchPayload> out_;
};

class BenchSink final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx.subscribe<BenchPayload>(
        "in",
        [](const std::shared_ptr<const BenchPayload>& message) {
          const std::int64_t now = steady_ns();
          if (message->sent_ns != 0) {
            const std::lock_guard lock(g_record->mutex);
            g_record->latencies_us.push_back(static_cast<double>(now - message->sent_ns) * 1e-3);
          }
          g_record->last_received_ns.store(now);
          g_record->received.fetch_add(1);
        },
        SubscribeOptions{64, QueuePolicy::block, true, "payloads"});
  }
};

ComponentSpec component(const std::string& name, const std::string& type) {
  ComponentSpec spec;
  spec.name = name;
  spec.type = type;
  spec.where = SourceLocation{"<bench>", 0, 0};
  return spec;
}

void set_param(ComponentSpec& spec, const std::string& name, const std::string& value) {
  spec.params[name] = ProvidedParam{YAML::Load(value), spec.where};
}

void run_case(const ComponentRegistry& registry, ExecutorKind executor, std::size_t bytes, int subscribers,
              int count, int period_us, bool burst) {
  GraphSpec graph;
  graph.name = "transport_bench";
  graph.executor = executor;
  if (executor == ExecutorKind::lockstep) {
    graph.clock = ClockKind::sim;
    graph.realtime_factor = 0;
  }
  graph.stop_timeout = std::chrono::seconds(5);
  ComponentSpec source = component("source", "bench.source");
  set_param(source, "bytes", std::to_string(bytes));
  set_param(source, "count", std::to_string(count));
  set_param(source, "burst", burst ? "true" : "false");
  set_param(source, "subscribers", std::to_string(subscribers));
  set_param(source, "period_us", std::to_string(period_us));
  source.outputs.push_back({"out", "/bench", source.where});
  source.owns_clock = executor == ExecutorKind::lockstep;
  graph.components.push_back(source);
  for (int i = 0; i < subscribers; ++i) {
    ComponentSpec sink = component("sink" + std::to_string(i), "bench.sink");
    sink.inputs.push_back({"in", "/bench", std::nullopt, std::nullopt, sink.where});
    graph.components.push_back(sink);
  }
  auto built = build_graph(graph, registry);
  StopControl stop;
  run_graph(*built, stop, ExecutionLimits{std::chrono::seconds(60)}, /*log_stats=*/false);
}

}  // namespace

void run_transport_bench(const TransportBenchOptions& options, std::ostream& out) {
  ComponentRegistry registry;
  registry.add({"bench.source", "transport bench publisher",
                [] { return std::unique_ptr<Component>(new BenchSource()); }},
               "built-in");
  registry.add({"bench.sink", "transport bench subscriber",
                [] { return std::unique_ptr<Component>(new BenchSink()); }},
               "built-in");
  for (const ExecutorKind executor : {ExecutorKind::threaded, ExecutorKind::lockstep}) {
    for (const std::size_t bytes : options.payload_bytes) {
      for (const int subscribers : options.subscriber_counts) {
        BenchRecord latency;
        g_record = &latency;
        run_case(registry, executor, bytes, subscribers, options.latency_messages, options.latency_period_us,
                 false);
        BenchRecord throughput;
        g_record = &throughput;
        run_case(registry, executor, bytes, subscribers, options.throughput_messages, 1000, true);
        g_record = nullptr;
        const double seconds =
            static_cast<double>(throughput.last_received_ns.load() - throughput.first_sent_ns) * 1e-9;
        const double msgs_per_s = seconds > 0 ? options.throughput_messages / seconds : 0.0;
        out << "{\"bench\":\"transport\",\"transport\":\"intra\",\"executor\":\"" << to_string(executor)
            << "\",\"bytes\":" << bytes << ",\"subscribers\":" << subscribers
            << ",\"samples\":" << latency.latencies_us.size()
            << ",\"p50_us\":" << percentile(latency.latencies_us, 0.5)
            << ",\"p99_us\":" << percentile(latency.latencies_us, 0.99) << ",\"msgs_per_s\":" << msgs_per_s
            << "}\n"
            << std::flush;
      }
    }
  }
}

}  // namespace canopy::detail
