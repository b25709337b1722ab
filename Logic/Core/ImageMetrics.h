#pragma once
// Image comparison metrics used by tests and benchmarks.
#include "RGBImage.h"

namespace lao {

double meanSquaredError(const RGBImage& a, const RGBImage& b); // over all channels, 8-bit units
double psnr(const RGBImage& a, const RGBImage& b);             // dB, peak 255; +inf for identical images
// Mean luminance (Rec. 601 weights, 0..255) of the rectangle [x0, x1) x [y0, y1).
double meanLuminance(const RGBImage& img, int x0, int y0, int x1, int y1);

} // namespace lao
