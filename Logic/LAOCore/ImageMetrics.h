#pragma once
// Image comparison metrics used by tests and benchmarks.
#include "LAOCore/RGBImage.h"

namespace lao {

double meanSquaredError(const RGBImage& a, const RGBImage& b); // over all channels, 8-bit units
double psnr(const RGBImage& a, const RGBImage& b);             // dB, peak 255; +inf for identical images
// Mean luminance (Rec. 601 weights, 0..255) of the rectangle [x0, x1) x [y0, y1).
double meanLuminance(const RGBImage& img, int x0, int y0, int x1, int y1);
// Stripes and rings: for every line of the rectangle [x0, x1) x [y0, y1) (rows, or columns when `columns`)
// the largest periodic component of its luminance — the amplitude of a DFT bin of at least `minCycles`
// cycles over the line (slower ones are the surface's own shading) — relative to the line's mean; the mean
// over the lines whose mean luminance is above `minMean` (background lines are left out). A pattern at the
// voxel or slice period gives one strong bin; jitter's noise spreads over all of them.
double periodicComponent(const RGBImage& img, int x0, int y0, int x1, int y1, bool columns, int minCycles = 4,
                         double minMean = 20.0);
// The mean hue (degrees, 0 = red, 120 = green) of the rectangle, from its mean RGB.
double meanHue(const RGBImage& img, int x0, int y0, int x1, int y1);

} // namespace lao
