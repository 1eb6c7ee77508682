// The component types the host knows: type name -> factory, with where each came
// from (a plugin file, or "built-in" for types registered in code).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "canopy/component.hpp"

namespace canopy::detail {

struct RegisteredType {
  ComponentFactoryEntry entry;
  std::string origin;  // plugin path or "built-in"
};

class ComponentRegistry {
 public:
  // Throws std::runtime_error naming both origins when `type_name` is taken.
  void add(ComponentFactoryEntry entry, const std::string& origin);
  const RegisteredType* find(const std::string& type_name) const;
  std::vector<std::string> type_names() const;

 private:
  std::map<std::string, RegisteredType> types_;
};

}  // namespace canopy::detail
