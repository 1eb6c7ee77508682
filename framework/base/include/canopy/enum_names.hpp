// One style for enums that are read or written as text (parameters, logs, files): beside
// the enum, a table of names that argument-dependent lookup finds,
//   constexpr std::array<EnumName<Strategy>, 3> enum_names(Strategy) {
//     return {{{Strategy::none, "none"}, {Strategy::rigid, "rigid"}, {Strategy::elastic, "elastic"}}};
//   }
// and name_of, enum_from_name and enum_name_list work for it (parameters of that type too).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace canopy {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  enum_names(e);
};

// "unknown" for a value the table does not list.
template <NamedEnum E>
constexpr std::string_view name_of(E value) {
  for (const auto& n : enum_names(value))
    if (n.value == value) return n.name;
  return "unknown";
}

template <NamedEnum E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  for (const auto& n : enum_names(E{}))
    if (n.name == name) return n.value;
  return std::nullopt;
}

template <NamedEnum E>
std::vector<std::string> enum_name_list() {
  std::vector<std::string> names;
  for (const auto& n : enum_names(E{})) names.emplace_back(n.name);
  return names;
}

}  // namespace canopy
