// libFuzzer target: the map loader (core::loadMap: the map_server YAML, then the PGM or PNG it names). The
// first byte says which file the rest of the input is: even, the YAML (next to a valid tiny.pgm and tiny.png,
// so that seeds can name either); odd, the image, named by a fixed valid YAML.
#include "dtrrt/core/map_loader.hpp"

#include <cstdint>
#include <string_view>

#include "fuzz_files.hpp"

namespace {

// A 3x2 P5 map: free, unknown, occupied on the top row.
constexpr std::string_view kTinyPgm{"P5 3 2 255\n\xfe\xcd\x00\xfe\xfe\xfe", 17};
// A 1x1 8-bit grey PNG (white).
constexpr std::string_view kTinyPng{
    "\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\0\0\0\0\x3a\x7e\x9b\x55\0\0\0\x0aIDAT"
    "\x78\x9c\x63\xf8\x0f\0\x01\x01\x01\0\xb1\x38\xf6\x14\0\0\0\0IEND\xae\x42\x60\x82",
    67};
constexpr std::string_view kImageYaml{"image: image.bin\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\n"};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  using dtrrt::fuzz::writeScratch;
  writeScratch("tiny.pgm", kTinyPgm);
  writeScratch("tiny.png", kTinyPng);
  writeScratch("image.yaml", kImageYaml);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string yaml;
  if (data[0] % 2 == 0) {
    yaml = dtrrt::fuzz::writeScratch("map.yaml", data + 1, size - 1);
  } else {
    dtrrt::fuzz::writeScratch("image.bin", data + 1, size - 1);
    yaml = (dtrrt::fuzz::scratchDir() / "image.yaml").string();
  }
  auto grid = dtrrt::core::loadMap(yaml);
  // A loaded map is one the planner can take: as many cells as its size says.
  if (grid && (grid->width <= 0 || grid->height <= 0 ||
               grid->cells.size() != static_cast<std::size_t>(grid->width) * grid->height)) {
    __builtin_trap();
  }
  return 0;
}
