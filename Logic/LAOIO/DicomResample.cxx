// Resampling of an irregular slice stack (gantry tilt, shear, gaps, non-uniform spacing, non-orthogonal
// IOP) onto a regular grid. One rule covers all of them: an output point P is projected onto the planes of
// the two slices that bracket it along the normal; each slice is sampled bilinearly at that foot point
// (in its own pixel frame, so each slice's in-plane IPP offset counts) and the two values are blended
// linearly by distance along the normal.
#include "LAOIO/IOInternal.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace lao::detail {
namespace {

struct SliceFrame {
  glm::dvec3 ipp;
  double position;
};

struct Sampler {
  const float* pixels;
  int rows, columns;
  glm::dvec3 row, col, normal;
  double spacingX, spacingY; // between columns, between rows
  glm::dmat2 gramInverse;    // solves q = x*row + y*col for non-orthogonal row/col

  // Bilinear value at the foot of p on the plane of slice `frame`; false when outside the slice.
  bool sample(int slice, const glm::dvec3& ipp, const glm::dvec3& p, double& value) const {
    const glm::dvec3 q = p - ipp;
    const glm::dvec2 xy = gramInverse * glm::dvec2(glm::dot(q, row), glm::dot(q, col));
    const double x = xy.x / spacingX, y = xy.y / spacingY;
    const double eps = 1e-6;
    if (x < -eps || y < -eps || x > columns - 1 + eps || y > rows - 1 + eps) return false;
    const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, std::max(columns - 2, 0));
    const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, std::max(rows - 2, 0));
    const int x1 = std::min(x0 + 1, columns - 1), y1 = std::min(y0 + 1, rows - 1);
    const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
    const float* s = pixels + std::size_t(slice) * rows * columns;
    const auto at = [&](int i, int j) { return double(s[std::size_t(j) * columns + i]); };
    value =
        (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
    return true;
  }
};

} // namespace

std::vector<float> resampleSlices(const float* slices, const SeriesScan& series, const Geometry& out,
                                  float background) {
  const SliceHeader& f = series.slices.front();
  Sampler sampler{slices,         f.rows,           f.columns,         f.row,
                  f.col,          out.direction[2], f.pixelSpacing[1], f.pixelSpacing[0],
                  glm::dmat2(1.0)};
  const glm::dmat2 gram(glm::dot(f.row, f.row), glm::dot(f.row, f.col), glm::dot(f.row, f.col),
                        glm::dot(f.col, f.col));
  sampler.gramInverse = glm::inverse(gram);
  std::vector<SliceFrame> frames;
  for (const SliceHeader& h : series.slices) frames.push_back({h.ipp, glm::dot(h.ipp, sampler.normal)});

  std::vector<float> grid(out.voxelCount(), background);
  const auto planes = [&](int kBegin, int kEnd) {
    for (int k = kBegin; k < kEnd; ++k)
      for (int j = 0; j < out.dims.y; ++j)
        for (int i = 0; i < out.dims.x; ++i) {
          const glm::dvec3 p = out.indexToPhysical(glm::dvec3(i, j, k));
          const double d = glm::dot(p, sampler.normal);
          // Bracketing slices s0 <= d <= s1 (clamped at the ends of the stack).
          const auto it = std::upper_bound(frames.begin(), frames.end(), d,
                                           [](double v, const SliceFrame& fr) { return v < fr.position; });
          const int s1 = std::min(int(it - frames.begin()), int(frames.size()) - 1);
          const int s0 = std::max(s1 - 1, 0);
          const double span = frames[s1].position - frames[s0].position;
          const double t = span > 0 ? std::clamp((d - frames[s0].position) / span, 0.0, 1.0) : 0.0;
          double v0 = 0, v1 = 0;
          const bool ok0 = sampler.sample(s0, frames[s0].ipp, p, v0);
          const bool ok1 = sampler.sample(s1, frames[s1].ipp, p, v1);
          double v;
          if (ok0 && ok1)
            v = (1 - t) * v0 + t * v1;
          else if (ok0 && t <= 0.5) // at the edge of a shifted slice: only the nearer slice may stand in
            v = v0;
          else if (ok1 && t >= 0.5)
            v = v1;
          else
            continue;
          grid[(std::size_t(k) * out.dims.y + j) * out.dims.x + i] = static_cast<float>(v);
        }
  };
  const int threads = std::clamp(int(std::thread::hardware_concurrency()), 1, std::max(out.dims.z, 1));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(planes, out.dims.z * t / threads, out.dims.z * (t + 1) / threads);
  for (auto& th : pool) th.join();
  return grid;
}

} // namespace lao::detail
