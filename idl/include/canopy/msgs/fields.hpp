// The field lists of the catalog types, and the traits the generic field-by-field
// algorithms (introspection.hpp, cdr_check.hpp) dispatch on.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace canopy::msgs {

template <class T>
struct Fields;  // specialised by the generated catalog_registry.cpp

template <class T>
concept Introspectable = requires {
  Fields<T>::name;
};

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};
template <class T>
struct IsArray : std::false_type {};
template <class T, std::size_t N>
struct IsArray<std::array<T, N>> : std::true_type {};

}  // namespace canopy::msgs
