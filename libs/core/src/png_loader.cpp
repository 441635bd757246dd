// PNG reading through libpng, with its longjmp error handling kept inside this file.
#include <png.h>

#include <csetjmp>
#include <cstdint>
#include <cstdio>
#include <memory>

#include "dtrrt/core/map_loader.hpp"

namespace dtrrt::core {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};

// Everything touched after setjmp lives in this struct so that longjmp leaves no live C++ objects behind.
struct PngRead {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngRead() { png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr); }
};

void pngWarning(png_structp /*png*/, png_const_charp /*msg*/) {}

}  // namespace

Expected<GreyImage> loadPng(const std::string& path) {
  using R = Expected<GreyImage>;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) return R::failure("cannot open image " + path);
  unsigned char sig[8] = {};
  if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    return R::failure("image " + path + " is not a PNG");
  }
  PngRead r;
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, pngWarning);
  if (r.png == nullptr) return R::failure("libpng could not start");
  r.info = png_create_info_struct(r.png);
  if (r.info == nullptr) return R::failure("libpng could not start");
  GreyImage img;
  std::vector<png_bytep> rows;
  std::vector<std::uint8_t> buffer;
  if (setjmp(png_jmpbuf(r.png)) != 0) {  // NOLINT(cert-err52-cpp): libpng's error protocol
    return R::failure("image " + path + ": corrupt or truncated PNG");
  }
  png_init_io(r.png, file.get());
  png_set_sig_bytes(r.png, 8);
  png_read_info(r.png, r.info);
  const png_uint_32 w = png_get_image_width(r.png, r.info);
  const png_uint_32 h = png_get_image_height(r.png, r.info);
  // The PGM loader's bound on pixels too: without it a 68-byte PNG declaring 100000 x 100000 RGB had the
  // buffer below allocate 30 GB (std::bad_alloc, or the OOM killer) before libpng found no data.
  if (w == 0 || h == 0 || w > 100000 || h > 100000 || std::uint64_t{w} * h > 400000000ULL) {
    return R::failure("image " + path + ": bad PNG size " + std::to_string(w) + "x" + std::to_string(h));
  }
  png_set_strip_16(r.png);
  png_set_packing(r.png);
  png_set_expand(r.png);  // palette -> RGB, low-bit grey -> 8 bit, tRNS -> alpha
  png_set_strip_alpha(r.png);
  png_read_update_info(r.png, r.info);
  const int channels = png_get_channels(r.png, r.info);
  const std::size_t rowBytes = png_get_rowbytes(r.png, r.info);
  buffer.resize(rowBytes * h);
  rows.resize(h);
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = buffer.data() + y * rowBytes;
  png_read_image(r.png, rows.data());
  img.width = static_cast<int>(w);
  img.height = static_cast<int>(h);
  img.channels = channels;
  img.pixels.resize(static_cast<std::size_t>(w) * h);
  for (png_uint_32 y = 0; y < h; ++y) {
    for (png_uint_32 x = 0; x < w; ++x) {
      int sum = 0;
      for (int c = 0; c < channels; ++c) sum += rows[y][x * channels + c];
      img.pixels[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>(sum / channels);
    }
  }
  return img;
}

}  // namespace dtrrt::core
