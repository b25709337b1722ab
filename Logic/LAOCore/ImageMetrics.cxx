#include "LAOCore/ImageMetrics.h"

#include "LAOCore/Error.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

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

namespace {
void requireRectangle(const char* what, const RGBImage& img, int x0, int y0, int x1, int y1) {
  if (x0 < 0 || y0 < 0 || x1 > img.width || y1 > img.height || x0 >= x1 || y0 >= y1)
    throw Error(cat(what, ": rectangle [", x0, ",", x1, ")x[", y0, ",", y1, ") outside the ", img.width, "x",
                    img.height, " image"));
}
double luminance(const std::uint8_t* p) {
  return 0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2];
}
} // namespace

double periodicComponent(const RGBImage& img, int x0, int y0, int x1, int y1, bool columns, int minCycles,
                         double minMean) {
  requireRectangle("periodicComponent", img, x0, y0, x1, y1);
  const int lines = columns ? x1 - x0 : y1 - y0, n = columns ? y1 - y0 : x1 - x0;
  double sum = 0.0;
  int counted = 0;
  std::vector<double> v(n);
  for (int l = 0; l < lines; ++l) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) {
      v[i] = luminance(columns ? img.pixel(x0 + l, y0 + i) : img.pixel(x0 + i, y0 + l));
      mean += v[i] / n;
    }
    if (mean <= minMean) continue;
    double peak = 0.0;
    for (int f = std::max(1, minCycles); f <= n / 2; ++f) {
      std::complex<double> bin(0.0);
      for (int i = 0; i < n; ++i) bin += (v[i] - mean) * std::polar(1.0, -2.0 * M_PI * f * i / n);
      peak = std::max(peak, 2.0 * std::abs(bin) / n);
    }
    sum += peak / mean;
    ++counted;
  }
  return counted ? sum / counted : 0.0;
}

double meanHue(const RGBImage& img, int x0, int y0, int x1, int y1) {
  requireRectangle("meanHue", img, x0, y0, x1, y1);
  double r = 0.0, g = 0.0, b = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      r += p[0], g += p[1], b += p[2];
    }
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), c = hi - lo;
  if (c <= 0.0) return 0.0;
  double h = hi == r ? std::fmod((g - b) / c, 6.0) : hi == g ? (b - r) / c + 2.0 : (r - g) / c + 4.0;
  if (h < 0.0) h += 6.0;
  return 60.0 * h;
}

} // namespace lao
