#include "dds/sample_taker.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "log_output.hpp"

namespace canopy::detail {

namespace dds = eprosima::fastdds::dds;

void SampleTaker::take_all(dds::DataReader* reader,
                           const std::function<void(std::shared_ptr<void>)>& on_valid_sample) {
  msgs::DecodeRejections undecodable;
  const msgs::DecodeRejectionScope scope(undecodable);
  for (;;) {
    std::shared_ptr<void> sample = type_.create();
    dds::SampleInfo info;
    const std::uint64_t undecodable_before = undecodable.count;
    const bool taken = reader->take_next_sample(sample.get(), &info) == ReturnCode_t::RETCODE_OK;
    if (undecodable.count != undecodable_before)
      reject(undecodable.count - undecodable_before, "undecodable: " + undecodable.last_problem);
    if (!taken) return;
    if (!info.valid_data) continue;
    if (const std::string problem = type_.validate(sample.get()); !problem.empty()) {
      reject(1, "invalid: " + problem);
      continue;
    }
    on_valid_sample(std::move(sample));
  }
}

void SampleTaker::reject(std::uint64_t how_many, const std::string& problem) {
  const std::uint64_t before = rejected_.fetch_add(how_many);
  const std::uint64_t after = before + how_many;
  if (worth_a_log_line(before, after)) {
    write_log_line(LogLevel::warn, "dds", std::nullopt,
                   "dropped a " + type_.name + " sample on " + topic_ + ", " + problem + " (" +
                       std::to_string(after) + " dropped so far)");
  }
}

}  // namespace canopy::detail
