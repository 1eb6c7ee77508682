// Generic field-by-field algorithms over the generated message classes. The
// generator (idl/codegen) specialises Fields<T> for every catalog type with the list
// of its fields; everything here works for any such T, recursively.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "canopy/msgs/cdr_check.hpp"
#include "canopy/msgs/fields.hpp"
#include "canopy/msgs/type_support.hpp"
#include "sensor_msgs/msg/Image.h"

namespace canopy::msgs {

// ---- YAML output ----------------------------------------------------------------

inline std::string yaml_scalar(const std::string& v) {
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}
template <class T>
std::string yaml_scalar(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) return ".nan";
    if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
    char text[40];
    std::snprintf(text, sizeof text, std::is_same_v<T, float> ? "%.9g" : "%.17g", static_cast<double>(v));
    std::string s = text;
    if (s.find_first_of(".eE") == std::string::npos) s += ".0";
    return s;
  } else {
    return std::to_string(static_cast<long long>(v));
  }
}

template <class T>
void write_yaml_fields(std::ostream& out, const T& message, int indent, std::size_t max_elements);

template <class V>
void write_yaml_value(std::ostream& out, const std::string& name, const V& value, int indent,
                      std::size_t max_elements) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if constexpr (Introspectable<V>) {
    out << pad << name << ":\n";
    write_yaml_fields(out, value, indent + 2, max_elements);
  } else if constexpr (IsVector<V>::value || IsArray<V>::value) {
    using E = typename V::value_type;
    if constexpr (Introspectable<E>) {
      out << pad << name << ":" << (value.empty() ? " []" : "") << "\n";
      for (const auto& element : value) {
        std::ostringstream item;
        write_yaml_fields(item, element, indent + 2, max_elements);
        std::string text = item.str();
        text.replace(static_cast<std::size_t>(indent), 1, "-");  // "- " before the first field
        out << text;
      }
    } else {
      out << pad << name << ": [";
      const std::size_t shown = max_elements == 0 ? value.size() : std::min(value.size(), max_elements);
      for (std::size_t i = 0; i < shown; ++i) out << (i ? ", " : "") << yaml_scalar(value[i]);
      out << "]";
      if (shown < value.size()) out << "  # " << value.size() - shown << " more of " << value.size();
      out << "\n";
    }
  } else {
    out << pad << name << ": " << yaml_scalar(value) << "\n";
  }
}

template <class T>
void write_yaml_fields(std::ostream& out, const T& message, int indent, std::size_t max_elements) {
  Fields<T>::each(message, [&](const char* name, const auto& value) {
    write_yaml_value(out, name, value, indent, max_elements);
  });
}

// ---- YAML input -----------------------------------------------------------------

template <class T>
void read_yaml_fields(const YAML::Node& node, T& message, const std::string& path);

template <class V>
void read_yaml_value(const YAML::Node& node, V& value, const std::string& path) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument("field '" + path + "': " + what); };
  if constexpr (Introspectable<V>) {
    read_yaml_fields(node, value, path);
  } else if constexpr (IsVector<V>::value || IsArray<V>::value) {
    if (!node.IsSequence()) fail("expected a list");
    if constexpr (IsArray<V>::value) {
      if (node.size() != value.size()) {
        fail("expected exactly " + std::to_string(value.size()) + " elements, got " +
             std::to_string(node.size()));
      }
    } else {
      value.resize(node.size());
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      typename V::value_type element{};
      read_yaml_value(node[i], element, path + "[" + std::to_string(i) + "]");
      value[i] = std::move(element);
    }
  } else {
    if (!node.IsScalar()) fail("expected a single value");
    try {
      if constexpr (std::is_same_v<V, bool> || std::is_same_v<V, std::string> ||
                    std::is_floating_point_v<V>) {
        value = node.as<V>();
      } else if constexpr (sizeof(V) == 1) {
        const int wide = node.as<int>();  // yaml-cpp reads 8-bit types as characters
        if (wide < std::numeric_limits<V>::min() || wide > std::numeric_limits<V>::max())
          fail("out of range");
        value = static_cast<V>(wide);
      } else {
        value = node.as<V>();
      }
    } catch (const YAML::Exception&) {
      fail("cannot read '" + node.Scalar() + "' as this field's type");
    }
  }
}

template <class T>
void read_yaml_fields(const YAML::Node& node, T& message, const std::string& path) {
  if (node.IsNull()) return;
  if (!node.IsMap()) throw std::invalid_argument("field '" + path + "': expected a map of fields");
  std::vector<std::string> known;
  Fields<T>::each(message, [&](const char* name, auto& value) {
    known.emplace_back(name);
    if (const YAML::Node child = node[name])
      read_yaml_value(child, value, path.empty() ? name : path + "." + name);
  });
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string valid;
      for (const auto& k : known) valid += (valid.empty() ? "" : ", ") + k;
      throw std::invalid_argument("unknown field '" + (path.empty() ? key : path + "." + key) + "' of " +
                                  Fields<T>::name + "; fields: " + valid);
    }
  }
}

// ---- test pattern, validation ----------------------------------------------------

template <class T>
void fill_fields(T& message, std::uint32_t& counter);

template <class V>
void fill_value(V& value, std::uint32_t& counter) {
  if constexpr (Introspectable<V>) {
    fill_fields(value, counter);
  } else if constexpr (IsVector<V>::value) {
    value.resize(2 + counter % 3);
    for (auto& element : value) fill_value(element, counter);
  } else if constexpr (IsArray<V>::value) {
    for (auto& element : value) fill_value(element, counter);
  } else if constexpr (std::is_same_v<V, bool>) {
    value = (++counter % 2) == 1;
  } else if constexpr (std::is_same_v<V, std::string>) {
    value = "s" + std::to_string(++counter);
  } else if constexpr (std::is_floating_point_v<V>) {
    value = static_cast<V>(++counter) * static_cast<V>(0.25) - static_cast<V>(3);
  } else {
    value = static_cast<V>(++counter % 100);
  }
}

template <class T>
void fill_fields(T& message, std::uint32_t& counter) {
  Fields<T>::each(message, [&](const char*, auto& value) { fill_value(value, counter); });
}

std::string validate_image(const sensor_msgs::msg::Image& image, const std::string& path);

template <class T>
void validate_fields(const T& message, const std::string& path, std::string& error);

template <class V>
void validate_value(const V& value, const std::string& path, std::string& error) {
  if (!error.empty()) return;
  if constexpr (Introspectable<V>) {
    validate_fields(value, path, error);
  } else if constexpr (IsVector<V>::value || IsArray<V>::value) {
    for (std::size_t i = 0; i < value.size() && error.empty(); ++i) {
      validate_value(value[i], path + "[" + std::to_string(i) + "]", error);
    }
  } else if constexpr (std::is_floating_point_v<V>) {
    if (std::isnan(value)) error = "field '" + path + "' is NaN";
  }
}

template <class T>
void validate_fields(const T& message, const std::string& path, std::string& error) {
  if constexpr (std::is_same_v<T, sensor_msgs::msg::Image>) {
    error = validate_image(message, path);
    if (!error.empty()) return;
  }
  Fields<T>::each(message, [&](const char* name, const auto& value) {
    validate_value(value, path.empty() ? name : path + "." + name, error);
  });
}

// ---- the type-erased support of one type -----------------------------------------

template <class T, class PubSub>
MessageTypeSupport make_type_support(const char* dds_name) {
  MessageTypeSupport s;
  s.name = Fields<T>::name;
  s.dds_name = dds_name;
  s.create = [] { return std::shared_ptr<void>(std::make_shared<T>()); };
  s.make_dds_type = []() -> eprosima::fastdds::dds::TopicDataType* {
    return new CheckedPubSubType<T, PubSub>();
  };
  s.to_yaml = [](const void* sample, std::size_t max_elements) {
    std::ostringstream out;
    write_yaml_fields(out, *static_cast<const T*>(sample), 0, max_elements);
    return out.str();
  };
  s.from_yaml = [](const YAML::Node& node, void* sample) {
    read_yaml_fields(node, *static_cast<T*>(sample), "");
  };
  s.validate = [](const void* sample) {
    std::string error;
    validate_fields(*static_cast<const T*>(sample), "", error);
    return error;
  };
  s.check_cdr = &msgs::check_cdr<T>;
  s.fill_test_pattern = [](void* sample, std::uint32_t seed) { fill_fields(*static_cast<T*>(sample), seed); };
  s.equal = [](const void* a, const void* b) {
    return *static_cast<const T*>(a) == *static_cast<const T*>(b);
  };
  return s;
}

void register_catalog(std::vector<MessageTypeSupport>& types);  // generated

}  // namespace canopy::msgs
