#include "topic.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace canopy::detail {
namespace {

Envelope envelope(std::shared_ptr<const void> message, std::uint64_t sequence) {
  return Envelope{std::move(message), sequence, Time{}, WallClock::now()};
}

// Every subscriber receives the very pointer that was published: no copy.
TEST(Topic, HandsTheSamePointerToEverySubscriber) {
  Bus bus;
  Topic& topic = bus.topic("/t", "int");
  InputQueue a("/t", 4, QueuePolicy::drop_oldest, false), b("/t", 4, QueuePolicy::drop_oldest, false);
  topic.attach(&a);
  topic.attach(&b);
  auto message = std::make_shared<const std::vector<char>>(1 << 20);
  topic.publish(message, Time{5});
  Envelope ea, eb;
  ASSERT_TRUE(a.pop(ea));
  ASSERT_TRUE(b.pop(eb));
  EXPECT_EQ(ea.message.get(), message.get());
  EXPECT_EQ(eb.message.get(), message.get());
  EXPECT_EQ(ea.published_at, Time{5});
  EXPECT_EQ(topic.published(), 1u);
}

// drop_oldest keeps the newest `depth` messages and counts the drops.
TEST(InputQueue, DropOldestKeepsNewest) {
  InputQueue q("/t", 2, QueuePolicy::drop_oldest, false);
  for (std::uint64_t i = 0; i < 5; ++i) q.push(envelope(std::make_shared<int>(static_cast<int>(i)), i));
  Envelope e;
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.sequence, 3u);
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.sequence, 4u);
  EXPECT_FALSE(q.pop(e));
  EXPECT_EQ(q.stats().dropped, 3u);
  EXPECT_EQ(q.stats().delivered, 2u);
}

// block makes the publisher wait for room and loses nothing.
TEST(InputQueue, BlockWaitsForRoom) {
  InputQueue q("/t", 1, QueuePolicy::block, false);
  q.push(envelope(std::make_shared<int>(0), 0));
  std::atomic<bool> second_pushed{false};
  std::thread publisher([&] {
    q.push(envelope(std::make_shared<int>(1), 1));
    second_pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(second_pushed.load());
  Envelope e;
  ASSERT_TRUE(q.pop(e));
  publisher.join();
  EXPECT_TRUE(second_pushed.load());
  ASSERT_TRUE(q.pop(e));
  EXPECT_EQ(e.sequence, 1u);
  EXPECT_EQ(q.stats().dropped, 0u);
}

// Under lockstep, block grows the queue instead (one thread: waiting would deadlock).
TEST(InputQueue, LockstepBlockGrows) {
  InputQueue q("/t", 1, QueuePolicy::block, true);
  for (std::uint64_t i = 0; i < 3; ++i) q.push(envelope(std::make_shared<int>(0), i));
  EXPECT_EQ(q.stats().max_queued, 3u);
  EXPECT_EQ(q.stats().dropped, 0u);
}

// Closing a queue releases a blocked publisher, and counts what it refused.
TEST(InputQueue, CloseReleasesBlockedPublisher) {
  InputQueue q("/t", 1, QueuePolicy::block, false);
  q.push(envelope(std::make_shared<int>(0), 0));
  std::thread publisher([&] { q.push(envelope(std::make_shared<int>(1), 1)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.close();
  publisher.join();
  EXPECT_EQ(q.stats().dropped, 1u);
}

// Messages from one publisher arrive in order, with increasing bus sequence.
TEST(Topic, OrderPerPublisher) {
  Bus bus;
  Topic& topic = bus.topic("/t", "int");
  InputQueue q("/t", 100, QueuePolicy::drop_oldest, false);
  topic.attach(&q);
  for (int i = 0; i < 50; ++i) topic.publish(std::make_shared<const int>(i), Time{});
  Envelope e;
  for (int i = 0; i < 50; ++i) {
    ASSERT_TRUE(q.pop(e));
    EXPECT_EQ(*static_cast<const int*>(e.message.get()), i);
  }
  EXPECT_EQ(bus.next_sequence(), 50u);
}

}  // namespace
}  // namespace canopy::detail
