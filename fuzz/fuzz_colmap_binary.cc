// libFuzzer harness: COLMAP binary model reader.  Input = cameras.bin "CGSP" images.bin "CGSP"
// points3D.bin (a 4-byte separator, so mutations inside one file do not shift the others).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/colmap_fuzz_util.h"
#include "io/colmap_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& dir = certigeo_fuzz::TempDir();
  std::string_view parts[3];
  certigeo_fuzz::SplitThree(std::string_view(reinterpret_cast<const char*>(data), size), "CGSP",
                            parts);
  certigeo_fuzz::WriteFile(dir + "/cameras.bin", parts[0]);
  certigeo_fuzz::WriteFile(dir + "/images.bin", parts[1]);
  certigeo_fuzz::WriteFile(dir + "/points3D.bin", parts[2]);
  auto model = certigeo::io::ReadColmapModelBinary(dir);
  (void)model.ok();
  return 0;
}
