#include "LAOCore/Phantom.h"

#include "LAOCore/Error.h"
#include "LAOCore/Parallel.h"

#include <algorithm>
#include <cmath>

namespace lao {

namespace {
struct Ellipsoid {
  glm::dvec3 centre, radii;
  double level(const glm::dvec3& p) const { return glm::length((p - centre) / radii); } // 1 on the surface
};
// LPS: x left, y posterior, z superior.
const Ellipsoid kHead{{0, 0, 0}, {80, 95, 100}}, kSkull{{0, 0, 5}, {72, 87, 90}},
    kCavity{{0, 5, 25}, {12, 28, 14}}, kForamen{{0, 20, -85}, {14, 14, 20}};
const Ellipsoid kOrbits[2] = {{{-32, -80, -10}, {18, 30, 16}}, {{32, -80, -10}, {18, 30, 16}}};
} // namespace

double headPhantomHU(const glm::dvec3& p) {
  double hu = -1000.0;
  if (kHead.level(p) < 1.0) hu = 40.0; // scalp / soft tissue
  const double skull = kSkull.level(p);
  if (skull < 1.0 && skull > 0.9) hu = 1200.0; // cortical shell
  if (skull <= 0.9) hu = 30.0;                 // brain
  if (kCavity.level(p) < 1.0) hu = 5.0;        // ventricle-like cavity (CSF)
  for (const Ellipsoid& orbit : kOrbits)       // orbits: holes through the shell
    if (orbit.level(p) < 1.0) hu = std::min(hu, -200.0);
  if (kForamen.level(p) < 1.0) hu = std::min(hu, 20.0); // foramen magnum
  return hu;
}

namespace {
// True when every point within `reach` mm of p is on the same side of every surface as p, so the
// supersampled mean is headPhantomHU(p) exactly. level() changes by at most distance / (smallest radius).
bool farFromSurfaces(const glm::dvec3& p, double reach) {
  auto far = [&](const Ellipsoid& e, double surface) {
    const double r = std::min({e.radii.x, e.radii.y, e.radii.z});
    return std::abs(e.level(p) - surface) > reach / r * (1.0 + 1e-9) + 1e-12;
  };
  return far(kHead, 1.0) && far(kSkull, 1.0) && far(kSkull, 0.9) && far(kCavity, 1.0) &&
         far(kOrbits[0], 1.0) && far(kOrbits[1], 1.0) && far(kForamen, 1.0);
}
} // namespace

Geometry headPhantomGeometry(const glm::ivec3& dims) {
  if (glm::any(glm::lessThan(dims, glm::ivec3(kPhantomMinSide))) ||
      glm::any(glm::greaterThan(dims, glm::ivec3(kPhantomMaxSide))))
    throw Error(cat("phantom size ", dims.x, " x ", dims.y, " x ", dims.z, ": expected ", kPhantomMinSide,
                    " to ", kPhantomMaxSide, " voxels per side"));
  Geometry g;
  g.dims = dims;
  g.spacing = glm::dvec3(220.0 / std::max({dims.x, dims.y, dims.z}));
  g.origin = -0.5 * glm::dvec3(dims - 1) * g.spacing;
  return g;
}

void headPhantomSlices(const Geometry& g, int z0, int z1, std::int16_t* out) {
  const glm::ivec3 dims = g.dims;
  // 3x3x3 supersampling gives the partial-volume edges of a real scan instead of aliased binary steps; it is
  // skipped where no surface is within reach (the same result, most voxels).
  const double h = g.spacing.x / 3.0, reach = h * std::sqrt(3.0);
  parallelFor(static_cast<long>(z1 - z0) * dims.y, defaultThreadCount(), nullptr, [&](long row) {
    const int j = static_cast<int>(row % dims.y), k = z0 + static_cast<int>(row / dims.y);
    std::int16_t* line = out + static_cast<std::size_t>(row) * dims.x;
    for (int i = 0; i < dims.x; ++i) {
      const glm::dvec3 c = g.indexToPhysical(glm::dvec3(i, j, k));
      double sum = 0.0;
      if (farFromSurfaces(c, reach)) {
        sum = 27.0 * headPhantomHU(c);
      } else {
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) sum += headPhantomHU(c + h * glm::dvec3(dx, dy, dz));
      }
      line[i] = static_cast<std::int16_t>(std::lround(sum / 27.0));
    }
  });
}

Volume makeHeadPhantom(const glm::ivec3& dims) {
  Volume v(headPhantomGeometry(dims));
  headPhantomSlices(v.geometry, 0, dims.z, v.voxels.data());
  return v;
}

} // namespace lao
