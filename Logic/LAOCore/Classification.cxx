#include "LAOCore/Classification.h"
#include "LAOCore/VolumeSource.h"

#include "LAOCore/BlockPyramid.h"
#include "LAOCore/VolumeStats.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>

namespace lao {

HURange scalarRange(const Volume& v) {
  return volumeStats(v).range;
}

namespace {
std::atomic<long> scans{0};
}

const VolumeStats& volumeStats(const Volume& v) {
  if (v.voxels.empty()) throw Error("scalarRange: the volume has no voxels");
  // The pointer stays valid while the volume lives and its voxels are not modified().
  return *v.derived.stats([&v] {
    ++scans;
    auto s = std::make_shared<VolumeStats>();
    const auto mm = std::minmax_element(v.voxels.begin(), v.voxels.end());
    s->range = {*mm.first, *mm.second};
    return std::shared_ptr<const VolumeStats>(std::move(s));
  });
}

std::shared_ptr<const std::vector<double>> volumeHistogram(const Volume& v) {
  const HURange r = scalarRange(v);
  return v.derived.histogram([&] {
    return std::make_shared<const std::vector<double>>(histogram(
        v.voxels.size(), [&](std::size_t i) { return static_cast<double>(v.voxels[i]); }, r.lo, r.hi));
  });
}

long volumeStatsScans() {
  return scans;
}

HURange scalarRange(const BlockPyramid& py) {
  int lo = 32767, hi = -32768;
  for (int b = 0; b < py.blockCount(); ++b)
    lo = std::min<int>(lo, py.minimum(b)), hi = std::max<int>(hi, py.maximum(b));
  return {lo, hi};
}

double opacityUnitDistance(const LAOParameters& p, const Geometry& g) {
  if (p.opacityUnitDistance > 0.0) return p.opacityUnitDistance;
  return std::min({g.spacing.x, g.spacing.y, g.spacing.z});
}

double laoOpacity(const VolumeProperty& vp, const LAOParameters& p, double hu) {
  const double a = p.absorption.enabled ? p.absorption.opacity.evaluate(hu) : vp.scalarOpacity.evaluate(hu);
  return std::clamp(a, 0.0, 1.0);
}

double emissionStrength(const LAOParameters& p, double hu, glm::dvec3* color) {
  if (!p.emission.enabled) {
    *color = glm::dvec3(0.0);
    return 0.0;
  }
  *color = p.emission.color.evaluate(hu);
  return p.emission.gain * std::max(0.0, p.emission.strength.evaluate(hu));
}

std::vector<glm::vec4> laoClipPlanesInIndexSpace(const LAOParameters& p, const Geometry& g) {
  std::vector<glm::vec4> out;
  if (p.clipMode != ClipMode::Cropped) return out;
  for (const ClipPlane& c : p.clipPlanes) {
    const glm::dvec3 n = glm::normalize(c.normal);
    out.emplace_back(glm::vec3(g.spacing * (glm::transpose(g.direction) * n)),
                     static_cast<float>(glm::dot(n, g.origin - c.origin)));
  }
  return out;
}

bool removedByClip(const std::vector<glm::vec4>& planes, const glm::vec3& ijk) {
  for (const glm::vec4& c : planes)
    if (glm::dot(glm::vec3(c), ijk) + c.w < 0.0f) return true;
  return false;
}

glm::vec3 projectToKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk) {
  glm::vec3 p = ijk;
  for (int pass = 0; pass < 3; ++pass)
    for (const glm::vec4& c : planes) {
      const glm::vec3 n(c);
      const float at = glm::dot(n, p) + c.w;
      if (at < 0.0f) p -= (at / glm::dot(n, n)) * n * 1.0001f;
    }
  return p;
}

bool nearKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk, float reach) {
  for (const glm::vec4& c : planes) {
    const glm::vec3 n(c);
    if (glm::dot(n, ijk) + c.w + reach * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z)) < 0.0f) return false;
  }
  return true;
}

LookupTable<RenderSample> makeRenderTable(const VolumeProperty& vp, const LAOParameters& p, HURange r) {
  LookupTable<RenderSample> t;
  t.lo = r.lo;
  t.values.resize(static_cast<std::size_t>(r.hi - r.lo + 1));
  for (int hu = r.lo; hu <= r.hi; ++hu) {
    glm::dvec3 ecolor;
    const double s = emissionStrength(p, hu, &ecolor);
    RenderSample& e = t.values[hu - r.lo];
    e.colorOpacity = glm::vec4(glm::vec3(vp.color.evaluate(hu)),
                               static_cast<float>(std::clamp(vp.scalarOpacity.evaluate(hu), 0.0, 1.0)));
    e.emission = glm::vec3(ecolor * s);
  }
  return t;
}

bool visibleIndexBox(const Volume& v, const VolumeProperty& vp, glm::ivec3* lo, glm::ivec3* hi,
                     double threshold) {
  const HURange r = scalarRange(v);
  std::vector<std::uint8_t> shown(static_cast<std::size_t>(r.hi - r.lo + 1));
  for (int hu = r.lo; hu <= r.hi; ++hu) shown[hu - r.lo] = vp.scalarOpacity.evaluate(hu) > threshold;
  const glm::ivec3 d = v.geometry.dims;
  glm::ivec3 a(d), b(-1);
  std::size_t i = 0;
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y)
      for (int x = 0; x < d.x; ++x, ++i)
        if (shown[v.voxels[i] - r.lo]) {
          a = glm::min(a, glm::ivec3(x, y, z));
          b = glm::max(b, glm::ivec3(x, y, z));
        }
  if (b.x < 0) return false;
  *lo = a;
  *hi = b;
  return true;
}

bool visibleIndexBox(const VolumeSource& v, const VolumeProperty& vp, glm::ivec3* lo, glm::ivec3* hi,
                     double threshold) {
  std::vector<std::uint8_t> shown(65536); // every int16: the range is not known before the slabs are read
  for (int hu = -32768; hu <= 32767; ++hu) shown[hu + 32768] = vp.scalarOpacity.evaluate(hu) > threshold;
  const glm::ivec3 d = v.geometry().dims;
  const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
  std::vector<std::int16_t> slab(plane * 16);
  glm::ivec3 a(d), b(-1);
  for (int z0 = 0; z0 < d.z; z0 += 16) {
    const int z1 = std::min(d.z, z0 + 16);
    v.readSlices(z0, z1, slab.data());
    std::size_t i = 0;
    for (int z = z0; z < z1; ++z)
      for (int y = 0; y < d.y; ++y)
        for (int x = 0; x < d.x; ++x, ++i)
          if (shown[slab[i] + 32768]) {
            a = glm::min(a, glm::ivec3(x, y, z));
            b = glm::max(b, glm::ivec3(x, y, z));
          }
  }
  if (b.x < 0) return false;
  *lo = a;
  *hi = b;
  return true;
}

} // namespace lao
