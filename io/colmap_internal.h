// certigeo::io — internal declarations shared by colmap_text.cc and colmap_binary.cc.
#pragma once

#include <string>

#include "io/colmap_model.h"
#include "io/result.h"

namespace certigeo::io::detail {
/// Writes `data` to `path` (truncating).
Status WriteBytes(const std::string& path, const std::string& data);
/// Binary writer; the model is already validated and `dir` exists.
Status WriteColmapModelBinary(const ColmapModel& model, const std::string& dir);
}  // namespace certigeo::io::detail
