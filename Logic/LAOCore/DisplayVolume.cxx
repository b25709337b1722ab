#include "LAOCore/DisplayVolume.h"

#include "LAOCore/Classification.h"
#include "LAOCore/Parallel.h"

#include <algorithm>
#include <cmath>

namespace lao {

namespace {
// 16 bits per channel, as the HU: the step is at most unit / 32767 (3e-5 for light <= 1).
float lightUnit(const LightVolume* light, float fill) {
  float unit = std::max(1.0f, fill);
  if (light)
    for (const glm::vec3& l : light->voxels) unit = std::max({unit, l.x, l.y, l.z});
  return unit;
}

void scanRanges(DisplayVolume& d) {
  const int c = d.components;
  const std::size_t n = d.data->size() / c;
  short* v = d.data->data();
  for (int k = 0; k < c; ++k) d.lo[k] = 32767, d.hi[k] = -32768;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < c; ++k) {
      d.lo[k] = std::min(d.lo[k], v[c * i + k]);
      d.hi[k] = std::max(d.hi[k], v[c * i + k]);
    }
  for (int k = 1; k < c; ++k)
    if (d.lo[k] == d.hi[k] && n > 0) { // VTK would build that component's table over an empty range
      v[k] = static_cast<short>(d.hi[k] > -32768 ? d.hi[k] - 1 : d.hi[k] + 1);
      d.lo[k] = std::min(d.lo[k], v[k]);
      d.hi[k] = std::max(d.hi[k], v[k]);
    }
}
} // namespace

Geometry displayGrid(const Geometry& ct, int step) {
  if (step < 1) throw Error(cat("display grid step ", step, ": expected 1 or more"));
  Geometry g = ct;
  g.dims = (ct.dims - 1) / step + 1;
  g.spacing = ct.spacing * double(step);
  return g;
}

std::shared_ptr<const std::vector<std::int16_t>> displayHU(const Volume& ct, int step) {
  const Geometry grid = displayGrid(ct.geometry, step);
  return ct.derived.display(step, [&] {
    auto out = std::make_shared<std::vector<std::int16_t>>(grid.voxelCount());
    const glm::ivec3 d = grid.dims, n = ct.dims();
    std::vector<float> w(2 * step - 1);
    for (int t = 0; t < 2 * step - 1; ++t) w[t] = float(step - std::abs(t - step + 1)) / float(step * step);
    parallelFor(d.z, defaultThreadCount(), nullptr, [&](long k) {
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i) {
          float sum = 0.0f, weight = 0.0f; // weights renormalised where the tent leaves the volume
          for (int c = 0; c < 2 * step - 1; ++c) {
            const int z = int(k) * step + c - step + 1;
            if (z < 0 || z >= n.z) continue;
            for (int b = 0; b < 2 * step - 1; ++b) {
              const int y = j * step + b - step + 1;
              if (y < 0 || y >= n.y) continue;
              for (int a = 0; a < 2 * step - 1; ++a) {
                const int x = i * step + a - step + 1;
                if (x < 0 || x >= n.x) continue;
                const float wt = w[a] * w[b] * w[c];
                sum += wt * ct.at(x, y, z);
                weight += wt;
              }
            }
          }
          (*out)[grid.voxelCount() / d.z * k + std::size_t(j) * d.x + i] =
              static_cast<std::int16_t>(std::lround(sum / weight));
        }
    });
    return std::shared_ptr<const std::vector<std::int16_t>>(std::move(out));
  });
}

DisplayVolume packDisplayVolume(const Volume& ct, const LightVolume* light, float fill,
                                const DisplayOptions& options, const LAOParameters& clipping) {
  const Geometry grid = displayGrid(ct.geometry, options.step);
  if (light && !light->geometry.sameGrid(grid, 1e-4)) {
    const glm::ivec3 a = light->geometry.dims, b = grid.dims;
    throw Error(cat("LAO light on a ", a.x, "x", a.y, "x", a.z, " grid: expected the ",
                    options.step > 1 ? "display" : "CT's", " grid of ", b.x, "x", b.y, "x", b.z));
  }
  DisplayVolume d;
  d.geometry = grid;
  d.components = options.light == DisplayLight::RGB ? 4 : 2;
  d.unit = lightUnit(light, fill);
  const int c = d.components;
  const std::size_t n = grid.voxelCount();
  d.data = std::make_shared<std::vector<short>>(c * n);
  short* out = d.data->data();
  const float scale = 32767.0f / d.unit;
  auto stored = [&](float l) { return static_cast<short>(std::lround(std::max(0.0f, l) * scale)); };
  LAOParameters cut = clipping; // the view cuts in both clip modes (context mode differs in the light only)
  cut.clipMode = ClipMode::Cropped;
  const std::vector<glm::vec4> planes =
      options.maskClipped ? laoClipPlanesInIndexSpace(cut, grid) : std::vector<glm::vec4>{};
  const short air = static_cast<short>(scalarRange(ct).lo);
  const glm::ivec3 dims = grid.dims;
  const std::size_t slice = static_cast<std::size_t>(dims.x) * dims.y;
  const std::shared_ptr<const std::vector<std::int16_t>> hu =
      options.step > 1 ? displayHU(ct, options.step) : nullptr;
  const std::int16_t* voxels = hu ? hu->data() : ct.voxels.data();
  parallelFor(dims.z, defaultThreadCount(), nullptr, [&](long z) {
    for (std::size_t i = z * slice, e = i + slice; i < e; ++i) {
      short* o = out + c * i;
      const glm::vec3 l = light ? light->voxels[i] : glm::vec3(fill);
      const std::size_t r = i - z * slice;
      o[0] = voxels[i];
      if (c == 4)
        o[1] = stored(l.x), o[2] = stored(l.y), o[3] = stored(l.z);
      else
        o[1] = stored((l.x + l.y + l.z) / 3.0f);
      if (!planes.empty()) {
        const glm::vec3 ijk(static_cast<float>(r % dims.x), static_cast<float>(r / dims.x),
                            static_cast<float>(z));
        if (removedByClip(planes, ijk)) {
          o[0] = air;
          for (int k = 1; k < c; ++k) o[k] = 0;
        }
      }
    }
  });
  scanRanges(d);
  return d;
}

} // namespace lao
