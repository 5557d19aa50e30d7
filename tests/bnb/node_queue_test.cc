#include "bnb/node_queue.h"

#include <vector>

#include <gtest/gtest.h>

namespace certigeo::bnb {
namespace {

Node MakeNode(std::int64_t id, double bound, int depth) {
  Node n;
  n.id = id;
  n.bound = bound;
  n.depth = depth;
  return n;
}

TEST(NodeQueue, BestBoundThenDeeperThenOlder) {
  NodeQueue q;
  q.Push(MakeNode(0, 2.0, 1));
  q.Push(MakeNode(1, 1.0, 1));
  q.Push(MakeNode(2, 1.0, 3));
  q.Push(MakeNode(3, 1.0, 3));
  q.Push(MakeNode(4, -1.0, 0));
  q.Push(MakeNode(5, 2.0, 1));
  std::vector<std::int64_t> order;
  while (!q.Empty()) order.push_back(q.Pop().id);
  EXPECT_EQ(order, (std::vector<std::int64_t>{4, 2, 3, 1, 0, 5}));
}

TEST(NodeQueue, TopIsTheMinimumUnderRandomPushes) {
  NodeQueue q;
  std::uint64_t x = 12345;
  for (int i = 0; i < 500; ++i) {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    q.Push(MakeNode(i, static_cast<double>(x >> 60), static_cast<int>((x >> 50) % 5)));
  }
  Node prev = q.Pop();
  while (!q.Empty()) {
    Node next = q.Pop();
    EXPECT_TRUE(NodeQueue::Before(prev, next));
    prev = next;
  }
}

}  // namespace
}  // namespace certigeo::bnb
