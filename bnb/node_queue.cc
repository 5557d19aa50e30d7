#include "bnb/node_queue.h"

#include <algorithm>
#include <utility>

namespace certigeo::bnb {

namespace {

// std heaps keep the "largest" element in front: "larger" here means "popped earlier".
bool HeapLess(const Node& a, const Node& b) { return NodeQueue::Before(b, a); }

}  // namespace

bool NodeQueue::Before(const Node& a, const Node& b) {
  if (a.bound != b.bound) return a.bound < b.bound;
  if (a.depth != b.depth) return a.depth > b.depth;
  return a.id < b.id;
}

void NodeQueue::Push(Node node) {
  heap_.push_back(std::move(node));
  std::push_heap(heap_.begin(), heap_.end(), HeapLess);
}

Node NodeQueue::Pop() {
  std::pop_heap(heap_.begin(), heap_.end(), HeapLess);
  Node node = std::move(heap_.back());
  heap_.pop_back();
  return node;
}

}  // namespace certigeo::bnb
