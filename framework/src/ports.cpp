#include "canopy/ports.hpp"

namespace canopy {

std::string_view to_string(QueuePolicy policy) {
  return policy == QueuePolicy::block ? "block" : "drop_oldest";
}

std::optional<QueuePolicy> queue_policy_from_string(std::string_view text) {
  if (text == "drop_oldest") return QueuePolicy::drop_oldest;
  if (text == "block") return QueuePolicy::block;
  return std::nullopt;
}

}  // namespace canopy
