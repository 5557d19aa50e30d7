// JSON has no inf/nan: non-finite doubles are written as null.
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace certigeo::api {

inline nlohmann::json Number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace certigeo::api
