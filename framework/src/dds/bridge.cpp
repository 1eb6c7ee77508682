#include "dds/bridge.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/sample_taker.hpp"
#include "log_output.hpp"

namespace canopy::detail {

namespace dds = eprosima::fastdds::dds;

struct DdsBridge::Outgoing {
  std::string topic;
  const msgs::MessageTypeSupport* type;
  std::unique_ptr<InputQueue> queue;
  dds::DataWriter* writer = nullptr;
  std::atomic<std::uint64_t> sent{0};
  std::atomic<std::uint64_t> rejected{0};
};

struct DdsBridge::Incoming : public dds::DataReaderListener {
  Incoming(const msgs::MessageTypeSupport& type, const std::string& topic) : taker(type, topic) {}
  SampleTaker taker;
  Topic* bus_topic = nullptr;
  const std::function<Time()>* now;
  dds::DataReader* reader = nullptr;
  std::atomic<std::uint64_t> received{0};

  void on_data_available(dds::DataReader* from) override {
    taker.take_all(from, [&](std::shared_ptr<void> sample) {
      ++received;
      bus_topic->publish(std::shared_ptr<const void>(std::move(sample)), (*now)());
    });
  }
};

DdsBridge::DdsBridge(BuiltGraph& graph, const std::string& process_name) {
  participant_ =
      std::make_unique<DdsParticipant>(effective_discovery(graph.spec.dds), dds_domain_from_environment(),
                                       "canopy/" + graph.spec.name + "/" + process_name);
  for (const auto& bridged : graph.bridged_topics) {
    const auto* type = msgs::find_message_type(bridged.type);
    const TopicQos qos = graph.spec.dds.qos_for(bridged.topic, bridged.type);
    Topic& bus_topic = graph.bus->topic(bridged.topic, bridged.type);
    if (bridged.outgoing) {
      auto out = std::make_unique<Outgoing>();
      out->topic = bridged.topic;
      out->type = type;
      out->queue = std::make_unique<InputQueue>(bridged.topic, qos.depth, QueuePolicy::drop_oldest, false);
      out->queue->set_notify([this] {
        {
          const std::lock_guard lock(mutex_);
          pending_ = true;
        }
        work_.notify_one();
      });
      out->writer = participant_->create_writer(bridged.topic, *type, qos);
      bus_topic.attach(out->queue.get());
      outgoing_.push_back(std::move(out));
    }
    if (bridged.incoming) {
      auto in = std::make_unique<Incoming>(*type, bridged.topic);
      in->bus_topic = &bus_topic;
      in->now = &now_;
      in->reader = participant_->create_reader(bridged.topic, *type, qos, in.get());
      incoming_.push_back(std::move(in));
    }
  }
  writer_ = std::thread([this] { write_loop(); });
}

DdsBridge::~DdsBridge() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_.notify_one();
  writer_.join();
  for (auto& out : outgoing_) out->queue->close();
  participant_.reset();  // deletes readers first: no listener runs after this
}

void DdsBridge::write_loop() {
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      work_.wait(lock, [&] { return stopping_ || pending_; });
      if (stopping_) return;
      pending_ = false;
    }
    for (auto& out : outgoing_) {
      Envelope envelope;
      while (out->queue->pop(envelope)) {
        // The in-process object is exactly the generated type: written as is.
        if (out->writer->write(const_cast<void*>(envelope.message.get()),
                               eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
            ReturnCode_t::RETCODE_OK) {
          ++out->sent;
        } else if (const auto before = out->rejected++; worth_a_log_line(before, before + 1)) {
          write_log_line(LogLevel::warn, "dds", std::nullopt, "writing " + out->topic + " failed");
        }
      }
    }
  }
}

std::vector<BridgeStats> DdsBridge::stats() const {
  std::vector<BridgeStats> rows;
  for (const auto& out : outgoing_)
    rows.push_back({out->topic, true, out->sent.load(), 0, out->rejected.load()});
  for (const auto& in : incoming_)
    rows.push_back({in->taker.topic(), false, 0, in->received.load(), in->taker.rejected()});
  return rows;
}

}  // namespace canopy::detail
