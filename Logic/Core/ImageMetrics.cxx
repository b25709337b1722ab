#include "ImageMetrics.h"

#include "Error.h"

#include <cmath>
#include <limits>

namespace lao {

double meanSquaredError(const RGBImage& a, const RGBImage& b) {
  if (a.width != b.width || a.height != b.height)
    throw Error(cat("image sizes differ: ", a.width, "x", a.height, " vs ", b.width, "x", b.height));
  if (a.rgb.empty()) throw Error("meanSquaredError: empty images");
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = static_cast<double>(a.rgb[i]) - b.rgb[i];
    sum += d * d;
  }
  return sum / static_cast<double>(a.rgb.size());
}

double psnr(const RGBImage& a, const RGBImage& b) {
  const double mse = meanSquaredError(a, b);
  return mse == 0.0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
}

double meanLuminance(const RGBImage& img, int x0, int y0, int x1, int y1) {
  if (x0 < 0 || y0 < 0 || x1 > img.width || y1 > img.height || x0 >= x1 || y0 >= y1)
    throw Error(cat("meanLuminance: rectangle [", x0, ",", x1, ")x[", y0, ",", y1, ") outside the ",
                    img.width, "x", img.height, " image"));
  double sum = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      sum += 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
    }
  return sum / (static_cast<double>(x1 - x0) * (y1 - y0));
}

} // namespace lao
