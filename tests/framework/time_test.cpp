#include "canopy/time.hpp"

#include <gtest/gtest.h>

#include "canopy/message.hpp"

namespace canopy {
namespace {

// Times print as seconds with all nine nanosecond digits, negative ones too.
TEST(Time, PrintsSecondsWithNanoseconds) {
  EXPECT_EQ(to_string(Time{1'500'000'001}), "1.500000001s");
  EXPECT_EQ(to_string(Time{-2'000'000'000}), "-2.000000000s");
  EXPECT_EQ(Time::from_seconds(0.25) + std::chrono::milliseconds(250), Time{500'000'000});
}

struct Stamped {
  std::int64_t stamp_ns = 42;
};
struct Unstamped {};

// Error reports find a message's stamp when its type has one.
TEST(MessageStamp, DetectsStampMembers) {
  EXPECT_EQ(message_stamp(Stamped{}), Time{42});
  EXPECT_FALSE(message_stamp(Unstamped{}).has_value());
  EXPECT_EQ(MessageTraits<Unstamped>::name(), "canopy::(anonymous namespace)::Unstamped");
}

}  // namespace
}  // namespace canopy
