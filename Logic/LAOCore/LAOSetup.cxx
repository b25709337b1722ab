#include "LAOCore/LAOSetup.h"

#include "LAOCore/PackedVolume.h"
#include "LAOCore/RayDirections.h"

#include <algorithm>
#include <cmath>

namespace lao {

LAOSetup::LAOSetup(const Geometry& g, HURange r, const VolumeProperty& vp, const LAOParameters& p)
    : geometry(g), offset(p.offset), radius(p.radius), range(r) {
  vp.validate();
  p.validate();
  dirs = rayDirections(p.rayFamily, p.subdivision);
  weights = directionalWeights(dirs, p.weightDirection, p.weightBias);

  // M equal steps of at most stepFactor x the finest spacing, so that sum l_i = 1 exactly.
  const double length = p.radius - p.offset;
  const double target = p.stepFactor * std::min({g.spacing.x, g.spacing.y, g.spacing.z});
  steps = std::max(1, static_cast<int>(std::ceil(length / target - 1e-9)));
  step = length / steps;
  unit = opacityUnitDistance(p, g);

  // Both absorption forms from the same alpha: halfT for the fixed half steps of the full-resolution
  // passes, tau for the variable extents of the packed ones.
  const double exponent = step / (2.0 * unit);
  for (int h = range.lo; h <= range.hi + 1; ++h) {
    const int hu = std::min(h, range.hi);
    const double alpha = laoOpacity(vp, p, hu);
    halfT.push_back(static_cast<float>(std::pow(1.0 - alpha, exponent)));
    tau.push_back(static_cast<float>(-std::log(std::max(1e-12, 1.0 - alpha))));
    glm::dvec3 color;
    const double strength = emissionStrength(p, hu, &color);
    emission.push_back(glm::vec3(color * strength));
    emissive = emissive || emission.back() != glm::vec3(0.0f);
  }
  clipIndex = laoClipPlanesInIndexSpace(p, g);
}

LAOSetup::LAOSetup(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p)
    : LAOSetup(pv.pyramid().geometry(), scalarRange(pv.pyramid()), vp, p) {}

bool LAOSetup::sameRays(const LAOSetup& o, const char** why) const {
  if (o.dirs != dirs || o.weights != weights || o.steps != steps || o.step != step || o.offset != offset ||
      o.radius != radius) {
    *why = "the rays or their sampling changed";
    return false;
  }
  if (o.emissive != emissive) {
    *why = "emission switched on or off (another kernel)";
    return false;
  }
  return true;
}

} // namespace lao
