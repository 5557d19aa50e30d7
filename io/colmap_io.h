// certigeo::io — COLMAP sparse model files, TEXT (cameras.txt, images.txt, points3D.txt) and
// BINARY (cameras.bin, images.bin, points3D.bin), as written by COLMAP 3.x.
//
// Binary layout (little-endian):
//   cameras.bin   u64 n; n x { u32 camera_id, i32 model_id, u64 width, u64 height, f64 params[k] }
//   images.bin    u64 n; n x { u32 image_id, f64 qw qx qy qz, f64 tx ty tz, u32 camera_id,
//                              char name[] '\0', u64 m, m x { f64 x, f64 y, u64 point3D_id } }
//                 (point3D_id 2^64-1 = none, mapped to -1)
//   points3D.bin  u64 n; n x { u64 point3D_id, f64 x y z, u8 r g b, f64 error, u64 L,
//                              L x { u32 image_id, u32 point2D_idx } }
// Readers load each file whole, check every count against the bytes left before allocating, and
// reject truncation and trailing bytes.  All readers run ValidateModel (see colmap_model.h).
#pragma once

#include <string>

#include "io/colmap_model.h"
#include "io/result.h"

namespace certigeo::io {

enum class ColmapFormat { kText, kBinary };

/// Reads a model from `dir`.  Uses the binary files if all three .bin files exist, otherwise the
/// text files; if neither complete set exists the error lists what is missing.
Result<ColmapModel> ReadColmapModel(const std::string& dir);
/// Reads the three text files from `dir`.
Result<ColmapModel> ReadColmapModelText(const std::string& dir);
/// Reads the three binary files from `dir`.
Result<ColmapModel> ReadColmapModelBinary(const std::string& dir);

/// Writes the model into `dir` (created if missing) as three text or three binary files.  Doubles
/// are written in shortest round-trip form, so text -> read gives bit-identical values.  Fails on
/// I/O errors and on models ValidateModel rejects or the format cannot hold (e.g. names with
/// line breaks, '\0' in names, leading/trailing blanks in text names).
Status WriteColmapModel(const ColmapModel& model, const std::string& dir, ColmapFormat format);

}  // namespace certigeo::io
