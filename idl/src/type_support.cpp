#include <algorithm>

#include "canopy/msgs/introspection.hpp"

namespace canopy::msgs {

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
