// example.recorder — writes every sample it receives as a CSV line (lossless queue).
//   inputs: in (canopy_msgs/msg/ScalarStamped)
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "canopy/component.hpp"
#include "canopy/example/sample_csv.hpp"
#include "sample_message.hpp"

namespace canopy::example {

class RecorderComponent final : public Component {
 public:
  void configure(Context& ctx) override {
    path_ = ctx.param("path", "-", "output CSV file ('-' = standard output)");
    ctx.subscribe<SampleMessage>(
        "in", [this](const SampleMessage& m) { write(to_csv_line(to_sample(m))); },
        SubscribeOptions{
            .queue_depth = 1000, .policy = QueuePolicy::block, .description = "samples to record"});
  }

  void start() override {
    if (path_ == "-") {
      file_ = stdout;
    } else {
      file_ = std::fopen(path_.c_str(), "w");
      if (file_ == nullptr) {
        throw std::runtime_error("cannot open '" + path_ + "' for writing: " + std::strerror(errno) +
                                 " (parameter path)");
      }
    }
    write(kSampleCsvHeader);
  }

  void stop() override {
    if (file_ != nullptr && file_ != stdout) std::fclose(file_);
    if (file_ == stdout) std::fflush(stdout);
    file_ = nullptr;
  }

  ~RecorderComponent() override { stop(); }

 private:
  void write(const std::string& text) {
    if (file_ != nullptr && std::fputs(text.c_str(), file_) < 0) {
      throw std::runtime_error("writing '" + path_ + "' failed: " + std::strerror(errno));
    }
  }

  std::string path_ = "-";
  std::FILE* file_ = nullptr;
};

}  // namespace canopy::example

CANOPY_REGISTER_COMPONENT(canopy::example::RecorderComponent, "example.recorder",
                          "Writes samples to a CSV file");
