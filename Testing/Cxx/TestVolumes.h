#pragma once
// Synthetic volumes with analytic content for the Core tests.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <cmath>
#include <functional>

namespace lao::test {

inline Geometry cube(int n, glm::dvec3 spacing = glm::dvec3(1.0)) {
  Geometry g;
  g.dims = glm::ivec3(n);
  g.spacing = spacing;
  return g;
}

// Fills HU from a function of the physical position (mm), rounded to int16.
inline Volume makeVolume(const Geometry& g, const std::function<double(const glm::dvec3&)>& hu) {
  Volume v(g);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i)
        v.at(i, j, k) = static_cast<std::int16_t>(std::lround(hu(g.indexToPhysical(glm::dvec3(i, j, k)))));
  return v;
}

// Opacity alpha (per Delta_0) for every HU; white.
inline VolumeProperty constantOpacity(double alpha) {
  VolumeProperty vp;
  vp.color.points = {{-4000, {1, 1, 1}}, {4000, {1, 1, 1}}};
  vp.scalarOpacity.points = {{-4000, alpha}, {4000, alpha}};
  return vp;
}

// Opacity 0 up to `edge`, 1 from edge + width on.
inline VolumeProperty stepOpacity(double edge, double width) {
  VolumeProperty vp;
  vp.color.points = {{-4000, {1, 1, 1}}, {4000, {1, 1, 1}}};
  vp.scalarOpacity.points = {{-4000, 0.0}, {edge, 0.0}, {edge + width, 1.0}, {4000, 1.0}};
  return vp;
}

// Bone-like TF over the head phantom (Phantom.h): skull opaque, soft tissue transparent.
inline VolumeProperty boneTF() {
  VolumeProperty vp;
  vp.color.points = {{-1000, {0.8, 0.6, 0.5}}, {1500, {1, 1, 0.9}}};
  vp.scalarOpacity.points = {{-1000, 0.0}, {100, 0.0}, {300, 0.6}, {1500, 0.9}};
  return vp;
}

} // namespace lao::test
