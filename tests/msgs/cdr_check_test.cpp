// The CDR pre-check of every catalog type: it accepts what Fast DDS serialises, and
// what it accepts Fast CDR decodes without throwing; everything else is refused by
// the registered type support with a reason, never thrown.
#include "canopy/msgs/type_support.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "canopy/msgs/all.hpp"

namespace canopy::msgs {
namespace {

using ::testing::HasSubstr;
using Payload =
    eprosima::fastrtps::rtps::SerializedPayload_t;  // neither copied nor moved: it owns raw memory

using Bytes = std::vector<std::uint8_t>;

class CatalogCdr : public ::testing::TestWithParam<std::string> {
 protected:
  const MessageTypeSupport& type() const { return *find_message_type(GetParam()); }
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> dds{type().make_dds_type()};

  Bytes serialize(const void* sample) const {
    Payload payload(dds->getSerializedSizeProvider(const_cast<void*>(sample))());
    EXPECT_TRUE(dds->serialize(const_cast<void*>(sample), &payload));
    return {payload.data, payload.data + payload.length};
  }
  // What the registered type support makes of `bytes`, charging refusals to `rejections`.
  bool decodes(const Bytes& bytes, DecodeRejections& rejections) const {
    Payload payload(static_cast<std::uint32_t>(bytes.size()));
    std::copy(bytes.begin(), bytes.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(bytes.size());
    auto sample = type().create();
    const DecodeRejectionScope scope(rejections);
    return dds->deserialize(&payload, sample.get());
  }
  std::string check(const Bytes& bytes) const { return type().check_cdr(bytes.data(), bytes.size()); }
  // A default sample (empty sequences and strings) and one with every field set.
  std::vector<Bytes> valid_payloads() const {
    auto empty = type().create();
    auto filled = type().create();
    type().fill_test_pattern(filled.get(), 3);
    return {serialize(empty.get()), serialize(filled.get())};
  }
};

// Every byte of what Fast DDS writes is needed: no prefix is accepted.
TEST_P(CatalogCdr, AcceptsWhatFastDdsWritesAndNoPrefixOfIt) {
  for (const Bytes& payload : valid_payloads()) {
    DecodeRejections rejections;
    EXPECT_EQ(check(payload), "");
    EXPECT_TRUE(decodes(payload, rejections));
    EXPECT_EQ(rejections.count, 0u);
    for (std::size_t length = 0; length < payload.size(); ++length) {
      const Bytes cut(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(length));
      EXPECT_NE(check(cut), "") << "prefix of " << length << " bytes";
      EXPECT_FALSE(decodes(cut, rejections));
    }
    EXPECT_EQ(rejections.count, payload.size());
  }
}

// Any byte set to 2 or 0xff: when the check passes, Fast CDR decodes it; when not, the
// type support refuses it without throwing.
TEST_P(CatalogCdr, EveryCorruptedByteIsDecodedOrRefusedNeverThrown) {
  for (const Bytes& payload : valid_payloads()) {
    for (std::size_t at = 4; at < payload.size(); ++at) {
      for (const std::uint8_t value : {std::uint8_t{2}, std::uint8_t{0xff}}) {
        Bytes corrupted = payload;
        corrupted[at] = value;
        DecodeRejections rejections;
        const bool accepted = check(corrupted).empty();
        EXPECT_EQ(decodes(corrupted, rejections), accepted) << "byte " << at << " = " << int{value};
        EXPECT_EQ(rejections.count, accepted ? 0u : 1u);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Catalog, CatalogCdr, ::testing::ValuesIn(catalog_names()), [](const auto& info) {
  std::string name = info.param;
  std::replace(name.begin(), name.end(), '/', '_');
  return name;
});

template <class T>
std::vector<std::uint8_t> encode(const T& message, eprosima::fastcdr::Cdr::Endianness endianness) {
  std::vector<char> buffer(T::getCdrSerializedSize(message) + 64);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, endianness, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  message.serialize(cdr);
  return {buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(cdr.getSerializedDataLength())};
}

std::string check(const char* type, const std::vector<std::uint8_t>& bytes) {
  return find_message_type(type)->check_cdr(bytes.data(), bytes.size());
}
std::string check(const char* type, const std::uint8_t* bytes, std::size_t size) {
  return find_message_type(type)->check_cdr(bytes, size);
}

TEST(CdrCheck, ReadsBothByteOrders) {
  sensor_msgs::msg::PointCloud2 cloud;
  cloud.header().frame_id("body");
  cloud.fields().resize(2);
  cloud.is_dense(true);
  cloud.data().assign(12, 7);
  for (const auto order :
       {eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS}) {
    auto bytes = encode(cloud, order);
    EXPECT_EQ(check("sensor_msgs/msg/PointCloud2", bytes), "");
    bytes.resize(bytes.size() - 2);  // is_dense and the last data byte
    EXPECT_THAT(check("sensor_msgs/msg/PointCloud2", bytes), HasSubstr("field 'data': 12 elements"));
  }
}

TEST(CdrCheck, NamesTheFieldAndTheProblem) {
  sensor_msgs::msg::CameraInfo info;
  info.roi().do_rectify(true);
  auto bytes = encode(info, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  bytes.back() = 2;  // do_rectify is the last byte
  EXPECT_THAT(check("sensor_msgs/msg/CameraInfo", bytes),
              HasSubstr("field 'roi.do_rectify': boolean byte 2 (must be 0 or 1)"));

  sensor_msgs::msg::Image image;
  image.data().resize(4);
  bytes = encode(image, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  const std::size_t length_at = bytes.size() - 8;  // data's length, then its 4 bytes
  std::fill_n(bytes.begin() + static_cast<std::ptrdiff_t>(length_at), 4, 0xff);
  EXPECT_THAT(check("sensor_msgs/msg/Image", bytes),
              HasSubstr("field 'data': 4294967295 elements of 1 bytes do not fit in the 4 bytes left"));

  visualization_msgs::msg::MarkerArray markers;
  markers.markers().resize(1);
  bytes = encode(markers, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS);
  std::fill_n(bytes.begin() + 4, 4, 0xff);  // the markers' count
  EXPECT_THAT(check("visualization_msgs/msg/MarkerArray", bytes),
              HasSubstr("field 'markers': 4294967295 elements of at least"));

  const std::uint8_t parameter_list[] = {0, 3, 0, 0};
  EXPECT_THAT(check("std_msgs/msg/Header", parameter_list, 4), HasSubstr("is not plain CDR"));
  EXPECT_THAT(check("std_msgs/msg/Header", parameter_list, 2), HasSubstr("shorter than"));
}

TEST(DecodeRejections, GoToTheInnermostScopeElseTheProcessCount) {
  const std::uint64_t unscoped = unscoped_decode_rejections();
  DecodeRejections outer;
  {
    const DecodeRejectionScope outer_scope(outer);
    note_decode_rejection("a/msg/A", "first");
    DecodeRejections inner;
    {
      const DecodeRejectionScope inner_scope(inner);
      note_decode_rejection("b/msg/B", "second");
    }
    EXPECT_EQ(inner.count, 1u);
    EXPECT_EQ(inner.last_problem, "b/msg/B: second");
    note_decode_rejection("a/msg/A", "third");
  }
  EXPECT_EQ(outer.count, 2u);
  EXPECT_EQ(outer.last_problem, "a/msg/A: third");
  note_decode_rejection("c/msg/C", "fourth");
  EXPECT_EQ(unscoped_decode_rejections(), unscoped + 1);
}

}  // namespace
}  // namespace canopy::msgs
