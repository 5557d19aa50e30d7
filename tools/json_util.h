// certigeo CLI — JSON helpers: non-finite doubles become null (JSON has no inf/nan).
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace certigeo::cli {

inline nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace certigeo::cli
