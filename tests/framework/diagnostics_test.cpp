#include "diagnostics.hpp"

#include <gtest/gtest.h>

namespace canopy::detail {
namespace {

// Suggestions put the closest name first, keeping the input order for ties.
TEST(NearestFirst, OrdersByEditDistance) {
  const auto sorted = nearest_first("example.signl", {"test.worker", "example.recorder", "example.signal"});
  ASSERT_EQ(sorted.size(), 3u);
  EXPECT_EQ(sorted[0], "example.signal");
  EXPECT_EQ(join_candidates("", {"a", "b"}), "a, b");
  EXPECT_EQ(join_candidates("x", {}), "(none)");
}

// Each error prints as file:line:col: error: message, with its hint below.
TEST(Diagnostics, FormatsLocationMessageAndHint) {
  Diagnostics d;
  d.error({"g.yaml", 3, 7}, "bad thing", "try this");
  d.error({"--set", 0, 0}, "other");
  EXPECT_FALSE(d.ok());
  EXPECT_EQ(d.format(), "g.yaml:3:7: error: bad thing\n    try this\n--set: error: other\n");
  const ValidationError error(d);
  EXPECT_EQ(error.diagnostics().errors().size(), 2u);
}

}  // namespace
}  // namespace canopy::detail
