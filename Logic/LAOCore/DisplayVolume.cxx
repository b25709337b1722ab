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

DisplayVolume packDisplayVolume(const Volume& ct, const LightVolume* light, float fill,
                                const DisplayOptions& options, const LAOParameters& clipping) {
  if (light && !light->geometry.sameGrid(ct.geometry, 1e-4)) {
    const glm::ivec3 a = light->geometry.dims, b = ct.geometry.dims;
    throw Error(cat("LAO light on a ", a.x, "x", a.y, "x", a.z, " grid: expected the CT's ", b.x, "x", b.y,
                    "x", b.z, " grid"));
  }
  DisplayVolume d;
  d.geometry = ct.geometry;
  d.components = options.light == DisplayLight::RGB ? 4 : 2;
  d.unit = lightUnit(light, fill);
  const int c = d.components;
  const std::size_t n = ct.voxels.size();
  d.data = std::make_shared<std::vector<short>>(c * n);
  short* out = d.data->data();
  const float scale = 32767.0f / d.unit;
  auto stored = [&](float l) { return static_cast<short>(std::lround(std::max(0.0f, l) * scale)); };
  LAOParameters cut = clipping; // the view cuts in both clip modes (context mode differs in the light only)
  cut.clipMode = ClipMode::Cropped;
  const std::vector<glm::vec4> planes =
      options.maskClipped ? laoClipPlanesInIndexSpace(cut, ct.geometry) : std::vector<glm::vec4>{};
  const short air = static_cast<short>(scalarRange(ct).lo);
  const glm::ivec3 dims = ct.geometry.dims;
  const std::size_t slice = static_cast<std::size_t>(dims.x) * dims.y;
  parallelFor(dims.z, defaultThreadCount(), nullptr, [&](long z) {
    for (std::size_t i = z * slice, e = i + slice; i < e; ++i) {
      short* o = out + c * i;
      const glm::vec3 l = light ? light->voxels[i] : glm::vec3(fill);
      o[0] = ct.voxels[i];
      if (c == 4)
        o[1] = stored(l.x), o[2] = stored(l.y), o[3] = stored(l.z);
      else
        o[1] = stored((l.x + l.y + l.z) / 3.0f);
      if (!planes.empty()) {
        const std::size_t r = i - z * slice;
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
