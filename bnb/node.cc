#include "bnb/node.h"

#include <algorithm>

namespace certigeo::bnb {

const char* ToString(Fix fix) {
  switch (fix) {
    case Fix::Free: return "Free";
    case Fix::Zero: return "Zero";
    case Fix::One: return "One";
  }
  return "?";
}

int CountState(const Node& node, Fix fix) {
  return static_cast<int>(std::count(node.state.begin(), node.state.end(), fix));
}

int FirstFree(const std::vector<Fix>& state) {
  const auto it = std::find(state.begin(), state.end(), Fix::Free);
  return it == state.end() ? -1 : static_cast<int>(it - state.begin());
}

bool IsFreeVar(const std::vector<Fix>& state, int var) {
  return var >= 0 && var < static_cast<int>(state.size()) && state[var] == Fix::Free;
}

}  // namespace certigeo::bnb
