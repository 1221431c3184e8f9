#pragma once
// 8-bit images for maps and pictures: PGM (P2 ASCII / P5 binary) and PNG (libpng), read and written.
// Rows are stored top row first, as in the files. Errors are std::runtime_error naming the file.
#include <cstdint>
#include <string>
#include <vector>

namespace flydar {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 1;                  // 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> pixels;  // row-major, top row first, `channels` bytes per pixel

  static Image make(int width, int height, int channels, std::uint8_t fill = 0);
  std::uint8_t* pixel(int x, int y) { return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels)]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels)];
  }
};

// PGM P2 or P5, maxval 1..65535 (values scaled to 0..255 when maxval != 255); comments allowed.
Image read_pgm(const std::string& path);
// Any PNG (palette, gray, RGB, with or without alpha, 1..16 bit) as 8-bit gray/GA/RGB/RGBA.
Image read_png(const std::string& path);
// PGM or PNG, chosen by the file's first bytes.
Image read_image(const std::string& path);

// Binary PGM (P5) of a 1-channel image, with an optional comment line.
void write_pgm(const std::string& path, const Image& gray, const std::string& comment = "");
// PNG of a 1..4-channel image.
void write_png(const std::string& path, const Image& image);

}  // namespace flydar
