#include "flydar/map/image_io.hpp"

#include <png.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace flydar {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Reads PGM header tokens (magic, width, height, maxval), skipping whitespace and # comments.
class PgmTokens {
 public:
  PgmTokens(const std::vector<std::uint8_t>& data, const std::string& path) : d_(data), path_(path) {}
  std::size_t pos() const { return pos_; }
  void skip_space_and_comments() {
    while (pos_ < d_.size()) {
      if (d_[pos_] == '#') {
        while (pos_ < d_.size() && d_[pos_] != '\n' && d_[pos_] != '\r') ++pos_;
      } else if (std::isspace(d_[pos_])) {
        ++pos_;
      } else {
        break;
      }
    }
  }
  long number(const char* what) {
    skip_space_and_comments();
    if (pos_ >= d_.size() || !std::isdigit(d_[pos_])) fail(path_, std::string("PGM: expected ") + what);
    long v = 0;
    while (pos_ < d_.size() && std::isdigit(d_[pos_])) {
      v = v * 10 + (d_[pos_] - '0');
      if (v > 1'000'000'000L) fail(path_, std::string("PGM: ") + what + " too large");
      ++pos_;
    }
    return v;
  }
  void single_whitespace() {
    if (pos_ >= d_.size() || !std::isspace(d_[pos_])) fail(path_, "PGM: expected whitespace after the header");
    ++pos_;
  }

 private:
  const std::vector<std::uint8_t>& d_;
  const std::string& path_;
  std::size_t pos_ = 2;
};

std::uint8_t scale_to_8bit(long v, long maxval) {
  if (v > maxval) v = maxval;
  return static_cast<std::uint8_t>((v * 255 + maxval / 2) / maxval);
}

}  // namespace

Image Image::make(int width, int height, int channels, std::uint8_t fill) {
  Image im;
  im.width = width;
  im.height = height;
  im.channels = channels;
  im.pixels.assign(std::size_t(width) * std::size_t(height) * std::size_t(channels), fill);
  return im;
}

Image read_pgm(const std::string& path) {
  const std::vector<std::uint8_t> d = read_all(path);
  if (d.size() < 2 || d[0] != 'P' || (d[1] != '2' && d[1] != '5')) fail(path, "not a PGM file (expected P2 or P5)");
  const bool binary = d[1] == '5';
  PgmTokens tok(d, path);
  const long w = tok.number("width");
  const long h = tok.number("height");
  const long maxval = tok.number("maxval");
  if (w <= 0 || h <= 0 || w > 100000 || h > 100000) fail(path, "PGM: bad size " + std::to_string(w) + "x" + std::to_string(h));
  if (maxval <= 0 || maxval > 65535) fail(path, "PGM: maxval must lie in 1..65535");
  Image im = Image::make(static_cast<int>(w), static_cast<int>(h), 1);
  const std::size_t n = im.pixels.size();
  if (binary) {
    tok.single_whitespace();
    std::size_t p = tok.pos();
    const std::size_t bytes_per = maxval > 255 ? 2 : 1;
    if (d.size() - p < n * bytes_per) fail(path, "PGM: truncated pixel data");
    for (std::size_t i = 0; i < n; ++i) {
      long v = d[p++];
      if (bytes_per == 2) v = (v << 8) | d[p++];  // big-endian, as the format says
      im.pixels[i] = maxval == 255 ? static_cast<std::uint8_t>(v) : scale_to_8bit(v, maxval);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) im.pixels[i] = scale_to_8bit(tok.number("pixel value"), maxval);
  }
  return im;
}

Image read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) fail(path, std::string("PNG: ") + png.message);
  const bool alpha = (png.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  const bool color = (png.format & PNG_FORMAT_FLAG_COLOR) != 0;
  png.format = color ? (alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB) : (alpha ? PNG_FORMAT_GA : PNG_FORMAT_GRAY);
  Image im = Image::make(static_cast<int>(png.width), static_cast<int>(png.height),
                         static_cast<int>(PNG_IMAGE_PIXEL_CHANNELS(png.format)));
  if (!png_image_finish_read(&png, nullptr, im.pixels.data(), 0, nullptr)) {
    const std::string msg = png.message;
    png_image_free(&png);
    fail(path, "PNG: " + msg);
  }
  return im;
}

Image read_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (in.gcount() >= 2 && magic[0] == 'P' && (magic[1] == '2' || magic[1] == '5')) return read_pgm(path);
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (in.gcount() == 8 && std::memcmp(magic, kPng, 8) == 0) return read_png(path);
  fail(path, "unsupported image format (expected PGM P2/P5 or PNG)");
}

void write_pgm(const std::string& path, const Image& gray, const std::string& comment) {
  if (gray.channels != 1) fail(path, "write_pgm needs a 1-channel image");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) fail(path, "cannot be created");
  std::string header = "P5\n";
  if (!comment.empty()) header += "# " + comment + "\n";
  header += std::to_string(gray.width) + " " + std::to_string(gray.height) + "\n255\n";
  bool ok = std::fwrite(header.data(), 1, header.size(), f) == header.size();
  ok = ok && std::fwrite(gray.pixels.data(), 1, gray.pixels.size(), f) == gray.pixels.size();
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) fail(path, "write failed");
}

void write_png(const std::string& path, const Image& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  switch (image.channels) {
    case 1: png.format = PNG_FORMAT_GRAY; break;
    case 2: png.format = PNG_FORMAT_GA; break;
    case 3: png.format = PNG_FORMAT_RGB; break;
    case 4: png.format = PNG_FORMAT_RGBA; break;
    default: fail(path, "write_png needs 1..4 channels");
  }
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.pixels.data(), 0, nullptr)) {
    fail(path, std::string("PNG: ") + png.message);
  }
}

}  // namespace flydar
