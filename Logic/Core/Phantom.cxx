#include "Phantom.h"

#include "Error.h"

#include <algorithm>
#include <cmath>

namespace lao {

Volume makeHeadPhantom(int n) {
  if (n < 16 || n > 1024) throw Error(cat("phantom size ", n, ": expected 16 to 1024 voxels per side"));
  Geometry g;
  g.dims = glm::ivec3(n);
  g.spacing = glm::dvec3(220.0 / n);
  g.origin = glm::dvec3(-110.0 + 0.5 * g.spacing.x);
  Volume v(g);
  // Ellipsoid "radius" in units of the semi-axes; LPS: x left, y posterior, z superior.
  auto ell = [](const glm::dvec3& p, const glm::dvec3& c, const glm::dvec3& r) {
    return glm::length((p - c) / r);
  };
  auto tissue = [&](const glm::dvec3& p) {
    double hu = -1000.0;
    const double head = ell(p, {0, 0, 0}, {80, 95, 100});
    if (head < 1.0) hu = 40.0; // scalp / soft tissue
    const double skull = ell(p, {0, 0, 5}, {72, 87, 90});
    if (skull < 1.0 && skull > 0.9) hu = 1200.0;          // cortical shell
    if (skull <= 0.9) hu = 30.0;                          // brain
    if (ell(p, {0, 5, 25}, {12, 28, 14}) < 1.0) hu = 5.0; // ventricle-like cavity (CSF)
    for (double side : {-32.0, 32.0})                     // orbits: holes through the shell
      if (ell(p, {side, -80, -10}, {18, 30, 16}) < 1.0) hu = std::min(hu, -200.0);
    if (ell(p, {0, 20, -85}, {14, 14, 20}) < 1.0) hu = std::min(hu, 20.0); // foramen magnum
    return hu;
  };
  // 3x3x3 supersampling gives the partial-volume edges of a real scan instead of aliased binary steps.
  const double h = g.spacing.x / 3.0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 c = g.indexToPhysical(glm::dvec3(i, j, k));
        double sum = 0.0;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) sum += tissue(c + h * glm::dvec3(dx, dy, dz));
        v.at(i, j, k) = static_cast<std::int16_t>(std::lround(sum / 27.0));
      }
  return v;
}

} // namespace lao
