// Shared helpers for the COLMAP harnesses: one temp dir per process, input split into three files.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace certigeo_fuzz {

/// A per-process directory under $TMPDIR, removed at exit.
inline const std::string& TempDir() {
  static const std::string dir = [] {
    std::error_code ec;
    auto base = std::filesystem::temp_directory_path(ec);
    if (ec) base = "/tmp";
    auto d = base / ("certigeo_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d, ec);
    static std::string to_remove;
    to_remove = d.string();
    std::atexit([] {
      std::error_code ec2;
      std::filesystem::remove_all(to_remove, ec2);
    });
    return d.string();
  }();
  return dir;
}

inline void WriteFile(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Splits `input` into exactly three parts on `sep` (missing parts are empty; a third
/// separator and everything after it stays in the last part).
inline void SplitThree(std::string_view input, std::string_view sep, std::string_view out[3]) {
  for (int i = 0; i < 2; ++i) {
    auto pos = input.find(sep);
    if (pos == std::string_view::npos) {
      out[i] = input;
      input = {};
    } else {
      out[i] = input.substr(0, pos);
      input.remove_prefix(pos + sep.size());
    }
  }
  out[2] = input;
}

}  // namespace certigeo_fuzz
