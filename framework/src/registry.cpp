#include "registry.hpp"

#include <stdexcept>

namespace canopy::detail {

void ComponentRegistry::add(ComponentFactoryEntry entry, const std::string& origin) {
  const auto it = types_.find(entry.type_name);
  if (it != types_.end()) {
    throw std::runtime_error("component type '" + entry.type_name + "' is registered twice: by " +
                             it->second.origin + " and by " + origin);
  }
  const std::string name = entry.type_name;
  types_.emplace(name, RegisteredType{std::move(entry), origin});
}

const RegisteredType* ComponentRegistry::find(const std::string& type_name) const {
  const auto it = types_.find(type_name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> ComponentRegistry::type_names() const {
  std::vector<std::string> names;
  for (const auto& [name, type] : types_) names.push_back(name);
  return names;
}

}  // namespace canopy::detail
