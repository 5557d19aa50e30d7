// certigeo::bnb — the open-node priority queue (best first).
//
// Order: smallest bound first; ties go to the deeper node (it is closer to a leaf and so to a new
// incumbent), then to the smaller id.  Ids are unique, so the order is total and the pop
// sequence is deterministic.
#pragma once

#include <cstddef>
#include <vector>

#include "bnb/node.h"

namespace certigeo::bnb {

class NodeQueue {
 public:
  /// `node.bound` must not be NaN.
  void Push(Node node);
  /// Removes and returns the best node.  Precondition: !Empty().
  Node Pop();
  /// Precondition: !Empty().
  const Node& Top() const { return heap_.front(); }
  bool Empty() const { return heap_.empty(); }
  std::size_t Size() const { return heap_.size(); }
  /// Removes every node.
  void Clear() { heap_.clear(); }
  /// Calls f(node) for every open node, in unspecified order.
  template <class F>
  void ForEach(F&& f) const {
    for (const Node& node : heap_) f(node);
  }

  /// True when `a` is popped before `b`.
  static bool Before(const Node& a, const Node& b);

 private:
  std::vector<Node> heap_;  // std heap with the best node at the front
};

}  // namespace certigeo::bnb
