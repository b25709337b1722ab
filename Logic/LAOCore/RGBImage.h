#pragma once
// An 8-bit RGB raster, row 0 at the top (as PNG stores it).
#include <cstdint>
#include <vector>

namespace lao {

struct RGBImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb; // 3 bytes per pixel, row-major, top row first

  RGBImage() = default;
  RGBImage(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* pixel(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

} // namespace lao
