#include <algorithm>
#include <csetjmp>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <png.h>

#include "mpcue/logs/file_io.hpp"
#include "mpcue/logs/input_error.hpp"
#include "mpcue/report/plot.hpp"

namespace mpcue {
namespace {

void append_to_string(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::string*>(png_get_io_ptr(png))
      ->append(reinterpret_cast<const char*>(data), length);
}

void no_flush(png_structp) {}

// The encoded PNG, in memory (so that file errors are reported like every other file error).
// libpng reports its own errors by longjmp to the setjmp below; nothing with a destructor lives
// between the two.
bool encode(const RgbImage& image, std::string& out) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, append_to_string, no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.pixels.data() +
                           static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

void write_png(const RgbImage& image, const std::filesystem::path& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3) {
    throw std::invalid_argument(
        fmt::format("write_png: a {}x{} image needs {} bytes, has {}", image.width, image.height,
                    std::max(image.width * image.height * 3, 0), image.pixels.size()));
  }
  std::string bytes;
  if (!encode(image, bytes)) {
    throw InputError(fmt::format("{}: cannot write: PNG encoding failed", path.string()));
  }
  detail::write_file(path, bytes);
}

}  // namespace mpcue
