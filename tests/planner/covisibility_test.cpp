#include "canopy/planner/covisibility.hpp"

#include <gtest/gtest.h>

namespace canopy::planner {
namespace {

// A chain 0 – 1 – … – 29 with a shortcut 29 – 2 (a loop closure).
CovisibilityGraph chain(bool loop) {
  CovisibilityGraph g;
  for (std::uint64_t k = 0; k + 1 < 30; ++k) g.add_edge(k, k + 1);
  if (loop) g.add_edge(29, 2);
  return g;
}

TEST(CovisibilityGraph, BreadthFirstStopsAtTheEdgeLimit) {
  const auto g = chain(false);
  const auto k = g.within(29, 15);
  EXPECT_EQ(k.size(), 16u);
  EXPECT_TRUE(k.contains(14));
  EXPECT_FALSE(k.contains(13));
  EXPECT_EQ(g.within(29, 0), std::set<std::uint64_t>{29});
  EXPECT_EQ(g.within(1000, 15), std::set<std::uint64_t>{1000});  // unknown keyframe: itself
}

TEST(CovisibilityGraph, LoopClosureBringsOldKeyframesBack) {
  const auto k = chain(true).within(29, 3);
  for (const std::uint64_t id : {0, 1, 2, 3, 4, 26, 27, 28, 29}) EXPECT_TRUE(k.contains(id)) << id;
  EXPECT_FALSE(k.contains(5));  // four edges: 29 – 2 – 3 – 4 – 5
  EXPECT_FALSE(k.contains(25));
}

TEST(CovisibilityGraph, SelfEdgesAreIgnored) {
  CovisibilityGraph g;
  g.add_edge(3, 3);
  g.add_keyframe(3);
  EXPECT_EQ(g.keyframes(), 1u);
  EXPECT_EQ(g.within(3, 5).size(), 1u);
}

// Submaps anchored at keyframes 0, 10, 20 host [0, 10), [10, 20), [20, …).
TEST(SubmapsHosting, SubmapsOfTheReachedKeyframes) {
  const std::map<std::uint64_t, std::uint64_t> anchors{{0, 0}, {1, 10}, {2, 20}};
  EXPECT_EQ(submaps_hosting(anchors, {25, 26}), (std::vector<std::uint64_t>{2}));
  EXPECT_EQ(submaps_hosting(anchors, {14, 25}), (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(submaps_hosting(anchors, {3}), (std::vector<std::uint64_t>{0}));
  EXPECT_TRUE(submaps_hosting(anchors, {}).empty());
  // The paper's loop closure: 15 edges from keyframe 29 over the shortcut reach submap 0.
  EXPECT_EQ(submaps_hosting(anchors, chain(true).within(29, 15)), (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(submaps_hosting(anchors, chain(false).within(29, 5)), (std::vector<std::uint64_t>{2}));
}

}  // namespace
}  // namespace canopy::planner
