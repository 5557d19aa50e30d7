// libFuzzer harness: GPS CSV parser (io::ParseGpsCsv).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/gps.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto records = certigeo::io::ParseGpsCsv(text, "fuzz.csv");
  if (records) {
    for (const auto& r : *records) {
      if (r.name.empty()) __builtin_trap();  // the parser promises non-empty names
    }
  }
  return 0;
}
