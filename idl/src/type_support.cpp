#include <algorithm>
#include <atomic>

#include "canopy/msgs/introspection.hpp"

namespace canopy::msgs {

namespace {
thread_local DecodeRejections* current_rejections = nullptr;
std::atomic<std::uint64_t> unscoped_rejections{0};
}  // namespace

DecodeRejectionScope::DecodeRejectionScope(DecodeRejections& into) : previous_(current_rejections) {
  current_rejections = &into;
}
DecodeRejectionScope::~DecodeRejectionScope() { current_rejections = previous_; }

void note_decode_rejection(std::string_view type, std::string_view problem) {
  if (current_rejections == nullptr) {
    ++unscoped_rejections;
    return;
  }
  ++current_rejections->count;
  current_rejections->last_problem = std::string(type) + ": " + std::string(problem);
}

std::uint64_t unscoped_decode_rejections() { return unscoped_rejections.load(); }

const std::vector<MessageTypeSupport>& catalog() {
  static const std::vector<MessageTypeSupport> types = [] {
    std::vector<MessageTypeSupport> all;
    register_catalog(all);
    return all;
  }();
  return types;
}

const MessageTypeSupport* find_message_type(std::string_view name) {
  for (const auto& type : catalog()) {
    if (type.name == name || type.dds_name == name) return &type;
    // "pkg/Type" without "msg/"
    const auto slash = type.name.find('/');
    if (name == type.name.substr(0, slash) + type.name.substr(type.name.rfind('/'))) return &type;
  }
  return nullptr;
}

std::vector<std::string> catalog_names() {
  std::vector<std::string> names;
  for (const auto& type : catalog()) names.push_back(type.name);
  return names;
}

}  // namespace canopy::msgs
