#pragma once
// PNG files through libpng. Errors come back as data (libpng's longjmp never crosses C++ frames).
#include <string>

#include "flydar/plot/canvas.hpp"

namespace flydar::plot {

struct PngStatus {
  bool ok = true;
  std::string error;  // why it failed, naming the file
  explicit operator bool() const { return ok; }
};

// Writes the canvas as an 8-bit RGBA PNG (RGB when every pixel is opaque, which is smaller).
PngStatus write_png(const std::string& path, const Canvas& canvas);

// Reads any PNG (palette, grey, 16-bit, with or without alpha) into an RGBA8 canvas.
PngStatus read_png(const std::string& path, Canvas& out);

}  // namespace flydar::plot
