#include "flydar/plot/png_io.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <vector>

namespace flydar::plot {

namespace {

// libpng reports errors through longjmp. Every function below that calls setjmp holds only
// trivially destructible locals, and all C++ objects (vectors, strings) live in the callers, so a
// longjmp never skips a destructor.
struct ErrorSink {
  char message[256] = {0};
};

void on_error(png_structp png, png_const_charp msg) {
  auto* sink = static_cast<ErrorSink*>(png_get_error_ptr(png));
  if (sink != nullptr) std::snprintf(sink->message, sizeof(sink->message), "%s", msg);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

// Returns 0 on success. `rows` points at height row pointers.
int write_rows(std::FILE* file, ErrorSink* sink, png_bytep* rows, png_uint_32 width,
               png_uint_32 height, bool with_alpha) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, sink, on_error, on_warning);
  if (png == nullptr) return 1;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    return 1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return 1;
  }
  png_init_io(png, file);
  // Level 3 with the "up" filter: a third of the time of libpng's defaults on plots and maps for
  // about 15% larger files (measured on the demo pictures).
  png_set_compression_level(png, 3);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, width, height, 8, with_alpha ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (!with_alpha) png_set_filler(png, 0, PNG_FILLER_AFTER);  // rows are RGBA; drop the 4th byte
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return 0;
}

// Two passes: header (sizes out), then pixels into `pixels` (4 * width * height bytes, allocated
// by the caller between the passes). Returns 0 on success.
int read_header(std::FILE* file, ErrorSink* sink, png_structp* png_out, png_infop* info_out,
                png_uint_32* width, png_uint_32* height) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, sink, on_error, on_warning);
  if (png == nullptr) return 1;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return 1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  png_init_io(png, file);
  png_set_user_limits(png, 1u << 15, 1u << 15);
  png_read_info(png, info);
  png_set_expand(png);        // palette -> RGB, grey < 8 bit -> 8 bit, tRNS -> alpha
  png_set_strip_16(png);
  png_set_gray_to_rgb(png);
  png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  *width = png_get_image_width(png, info);
  *height = png_get_image_height(png, info);
  if (png_get_rowbytes(png, info) != *width * 4) {
    std::snprintf(sink->message, sizeof(sink->message), "unsupported pixel layout");
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  *png_out = png;
  *info_out = info;
  return 0;
}

int read_pixels(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return 1;
  }
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return 0;
}

PngStatus failure(const std::string& what, const std::string& path, const ErrorSink& sink) {
  std::string msg = what + " " + path;
  if (sink.message[0] != '\0') msg += ": " + std::string(sink.message);
  return {false, msg};
}

}  // namespace

PngStatus write_png(const std::string& path, const Canvas& canvas) {
  if (canvas.empty()) return {false, "cannot write an empty image to " + path};
  bool opaque = true;
  const std::uint8_t* data = canvas.data();
  const std::size_t n = static_cast<std::size_t>(canvas.width()) * static_cast<std::size_t>(canvas.height());
  for (std::size_t i = 0; i < n && opaque; ++i) opaque = data[i * 4 + 3] == 255;
  std::vector<png_bytep> rows(static_cast<std::size_t>(canvas.height()));
  for (std::size_t y = 0; y < rows.size(); ++y) {
    rows[y] = const_cast<png_bytep>(data + y * static_cast<std::size_t>(canvas.width()) * 4);
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) return {false, "cannot open " + path + " for writing: " + std::strerror(errno)};
  ErrorSink sink;
  const int rc = write_rows(file, &sink, rows.data(), static_cast<png_uint_32>(canvas.width()),
                            static_cast<png_uint_32>(canvas.height()), !opaque);
  const bool closed = std::fclose(file) == 0;
  if (rc != 0) return failure("cannot write PNG", path, sink);
  if (!closed) return {false, "cannot write " + path + ": " + std::strerror(errno)};
  return {};
}

PngStatus read_png(const std::string& path, Canvas& out) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return {false, "cannot open " + path + ": " + std::strerror(errno)};
  unsigned char signature[8] = {0};
  if (std::fread(signature, 1, 8, file) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    std::fclose(file);
    return {false, path + " is not a PNG file"};
  }
  std::rewind(file);
  ErrorSink sink;
  png_structp png = nullptr;
  png_infop info = nullptr;
  png_uint_32 width = 0, height = 0;
  if (read_header(file, &sink, &png, &info, &width, &height) != 0) {
    std::fclose(file);
    return failure("cannot read PNG", path, sink);
  }
  Canvas image(static_cast<int>(width), static_cast<int>(height), colors::kTransparent);
  std::vector<png_bytep> rows(height);
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = image.data() + y * width * 4;
  const int rc = read_pixels(png, info, rows.data());
  std::fclose(file);
  if (rc != 0) return failure("cannot read PNG", path, sink);
  out = std::move(image);
  return {};
}

}  // namespace flydar::plot
