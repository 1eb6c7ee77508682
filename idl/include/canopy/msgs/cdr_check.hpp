// A structural check of a CDR payload (XCDR1, @final struct) against a catalog type,
// run before Fast CDR decodes it. Fast CDR 1.0 sizes a sequence from its length field
// before it checks that the bytes are there (a length of 0xffffffff is a 4 GiB
// allocation, or far more for a sequence of structs), and it throws for a boolean byte
// other than 0 or 1. This walk reads only lengths and booleans: once it passes,
// decoding allocates no more than the payload holds and cannot throw.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>
#include <type_traits>

#include <fastdds/dds/topic/TopicDataType.hpp>

#include "canopy/msgs/fields.hpp"
#include "canopy/msgs/type_support.hpp"

namespace canopy::msgs {

// Reads a CDR body with its alignment (relative to the end of the encapsulation).
class CdrCursor {
 public:
  CdrCursor(const std::uint8_t* body, std::size_t size, bool big_endian)
      : body_(body), size_(size), big_endian_(big_endian) {}

  // Moves past a primitive of `width` bytes (aligned to it); false when it does not fit.
  bool skip_primitive(std::size_t width) {
    if (!align(width) || size_ - position_ < width)
      return fail("ends inside a " + std::to_string(width) + "-byte value");
    position_ += width;
    return true;
  }
  bool read_bool() {
    if (size_ == position_) return fail("ends before a boolean");
    const std::uint8_t byte = body_[position_];
    if (byte > 1) return fail("boolean byte " + std::to_string(byte) + " (must be 0 or 1)");
    ++position_;
    return true;
  }
  bool read_length(std::uint32_t& length) {
    if (!align(4) || size_ - position_ < 4) return fail("ends inside a length");
    const std::uint8_t* b = body_ + position_;
    length = big_endian_
                 ? (std::uint32_t{b[0]} << 24 | std::uint32_t{b[1]} << 16 | std::uint32_t{b[2]} << 8 | b[3])
                 : (std::uint32_t{b[3]} << 24 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[1]} << 8 | b[0]);
    position_ += 4;
    return true;
  }
  // Moves past `count` elements of `width` bytes each (aligned once: they are contiguous).
  bool skip_elements(std::uint64_t count, std::size_t width) {
    if (count == 0) return true;
    if (!align(width) || (size_ - position_) / width < count)
      return fail(std::to_string(count) + " elements of " + std::to_string(width) +
                  " bytes do not fit in the " + std::to_string(size_ - position_) + " bytes left");
    position_ += static_cast<std::size_t>(count) * width;
    return true;
  }
  // True when `count` elements of at least `min_bytes` each can still fit.
  bool can_hold(std::uint64_t count, std::size_t min_bytes) {
    if (count <= (size_ - position_) / min_bytes) return true;
    return fail(std::to_string(count) + " elements of at least " + std::to_string(min_bytes) +
                " bytes do not fit in the " + std::to_string(size_ - position_) + " bytes left");
  }
  bool fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at body offset " + std::to_string(position_);
    return false;
  }
  // Prefixes the failure with the field it happened in (called while unwinding).
  void within(const std::string& field) {
    path_ = path_.empty() ? field : field + (path_[0] == '[' ? "" : ".") + path_;
  }
  std::string error() const { return path_.empty() ? error_ : "field '" + path_ + "': " + error_; }
  std::size_t position() const { return position_; }

 private:
  bool align(std::size_t width) {
    const std::size_t padding = (width - position_ % width) % width;
    if (size_ - position_ < padding) return false;
    position_ += padding;
    return true;
  }

  const std::uint8_t* body_;
  std::size_t size_;
  bool big_endian_;
  std::size_t position_ = 0;
  std::string error_;
  std::string path_;
};

template <class T>
bool check_cdr_fields(CdrCursor& cursor);
template <class V>
bool check_cdr_value(CdrCursor& cursor);

// The fewest bytes one value of type V takes in CDR (no padding counted).
template <class V>
std::size_t min_cdr_size() {
  if constexpr (std::is_arithmetic_v<V>) {
    return sizeof(V);
  } else if constexpr (std::is_same_v<V, std::string> || IsVector<V>::value) {
    return 4;
  } else if constexpr (IsArray<V>::value) {
    return std::tuple_size_v<V> * min_cdr_size<typename V::value_type>();
  } else {
    std::size_t total = 0;
    static const V prototype{};
    Fields<V>::each(prototype, [&](const char*, const auto& field) {
      total += min_cdr_size<std::decay_t<decltype(field)>>();
    });
    return total;
  }
}

template <class E>
bool check_cdr_elements(CdrCursor& cursor, std::uint64_t count) {
  if constexpr (std::is_same_v<E, bool>) {
    for (std::uint64_t i = 0; i < count; ++i)
      if (!cursor.read_bool()) return false;
    return true;
  } else if constexpr (std::is_arithmetic_v<E>) {
    return cursor.skip_elements(count, sizeof(E));
  } else {
    static const std::size_t min_bytes = std::max<std::size_t>(1, min_cdr_size<E>());
    if (!cursor.can_hold(count, min_bytes)) return false;
    for (std::uint64_t i = 0; i < count; ++i) {
      if (!check_cdr_value<E>(cursor)) {
        cursor.within("[" + std::to_string(i) + "]");
        return false;
      }
    }
    return true;
  }
}

template <class V>
bool check_cdr_value(CdrCursor& cursor) {
  if constexpr (std::is_same_v<V, bool>) {
    return cursor.read_bool();
  } else if constexpr (std::is_arithmetic_v<V>) {
    return cursor.skip_primitive(sizeof(V));
  } else if constexpr (std::is_same_v<V, std::string>) {
    std::uint32_t length = 0;
    return cursor.read_length(length) && cursor.skip_elements(length, 1);
  } else if constexpr (IsVector<V>::value) {
    std::uint32_t count = 0;
    return cursor.read_length(count) && check_cdr_elements<typename V::value_type>(cursor, count);
  } else if constexpr (IsArray<V>::value) {
    return check_cdr_elements<typename V::value_type>(cursor, std::tuple_size_v<V>);
  } else {
    return check_cdr_fields<V>(cursor);
  }
}

template <class T>
bool check_cdr_fields(CdrCursor& cursor) {
  static const T prototype{};
  bool ok = true;
  Fields<T>::each(prototype, [&](const char* name, const auto& field) {
    if (ok && !check_cdr_value<std::decay_t<decltype(field)>>(cursor)) {
      cursor.within(name);
      ok = false;
    }
  });
  return ok;
}

// "" when `payload` (encapsulation header, then body) holds a well-formed T; else what
// is wrong: the field, the byte offset and why.
template <class T>
std::string check_cdr(const std::uint8_t* payload, std::size_t size) {
  if (size < 4) return "shorter than the 4-byte encapsulation header";
  if (payload[0] != 0 || payload[1] > 1)
    return "encapsulation " + std::to_string(payload[0]) + "," + std::to_string(payload[1]) +
           " is not plain CDR (0,0 big-endian or 0,1 little-endian)";
  CdrCursor cursor(payload + 4, size - 4, payload[1] == 0);
  if (!check_cdr_fields<T>(cursor)) return cursor.error();
  return "";
}

// The generated Fast DDS type with a decoder that refuses malformed bytes instead of
// throwing (an exception would escape through Fast DDS into the reader's thread, and
// the sample would stay in the reader's history to be decoded again).
template <class T, class PubSub>
class CheckedPubSubType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (const std::string problem = check_cdr<T>(payload->data, payload->length); !problem.empty()) {
      note_decode_rejection(Fields<T>::name, problem);
      return false;
    }
    try {
      if (PubSub::deserialize(payload, data)) return true;
      note_decode_rejection(Fields<T>::name, "Fast CDR refused it");
    } catch (const std::exception& e) {
      note_decode_rejection(Fields<T>::name, e.what());
    }
    return false;
  }
};

}  // namespace canopy::msgs
