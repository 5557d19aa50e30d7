// libFuzzer harness: SDPA sparse reader (sdp::ReadSdpa from a stream).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "sdp/sdpa_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  certigeo::sdp::SdpaError error;
  auto problem = certigeo::sdp::ReadSdpa(in, "fuzz.dat-s", &error);
  if (problem) {
    // Round-trip through the writer: exercises the writer on every accepted problem.
    std::ostringstream out;
    std::string why;
    (void)certigeo::sdp::WriteSdpa(*problem, out, &why);
  }
  return 0;
}
