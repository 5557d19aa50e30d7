// libFuzzer harness: COLMAP text model reader.  Input = cameras.txt 0x1E images.txt 0x1E
// points3D.txt (0x1E, ASCII "record separator", splits the three files).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/colmap_fuzz_util.h"
#include "io/colmap_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& dir = certigeo_fuzz::TempDir();
  std::string_view parts[3];
  certigeo_fuzz::SplitThree(std::string_view(reinterpret_cast<const char*>(data), size),
                            std::string_view("\x1e", 1), parts);
  certigeo_fuzz::WriteFile(dir + "/cameras.txt", parts[0]);
  certigeo_fuzz::WriteFile(dir + "/images.txt", parts[1]);
  certigeo_fuzz::WriteFile(dir + "/points3D.txt", parts[2]);
  auto model = certigeo::io::ReadColmapModelText(dir);
  (void)model.ok();
  return 0;
}
