#pragma once
// Trilinear sampling in continuous index coordinates, shared by the LAO pass and the renderer.
// The caller guarantees 0 <= p <= dims - 1 on every axis and dims >= 2.
#include "LAOCore/Volume.h"

#include <algorithm>

namespace lao {

// How far past a sample's position the renderer reads the light grid, in voxels: its quadratic read takes
// trilinear reads at +-1/2 voxel (RenderSettings::quadraticLight). The LAO passes light every voxel such a
// read can reach from a visible cell (visibleVoxels, the packed plan's texel windows).
constexpr float kLightReadReach = 0.5f;

template <typename T, typename R> inline R trilinear(const Image<T>& img, const glm::vec3& p) {
  const glm::ivec3 d = img.dims();
  // Upper corner clamped so positions on the last plane stay in range.
  const int x0 = std::min(static_cast<int>(p.x), d.x - 2), y0 = std::min(static_cast<int>(p.y), d.y - 2),
            z0 = std::min(static_cast<int>(p.z), d.z - 2);
  const float fx = p.x - x0, fy = p.y - y0, fz = p.z - z0;
  const std::size_t sy = static_cast<std::size_t>(d.x), sz = static_cast<std::size_t>(d.x) * d.y;
  const T* c = img.voxels.data() + z0 * sz + y0 * sy + x0;
  const R c00 = R(c[0]) + fx * (R(c[1]) - R(c[0])), c10 = R(c[sy]) + fx * (R(c[sy + 1]) - R(c[sy]));
  const R c01 = R(c[sz]) + fx * (R(c[sz + 1]) - R(c[sz]));
  const R c11 = R(c[sz + sy]) + fx * (R(c[sz + sy + 1]) - R(c[sz + sy]));
  const R c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
  return c0 + fz * (c1 - c0);
}

inline bool insideIndexBox(const glm::ivec3& d, const glm::vec3& p) {
  return p.x >= 0.0f && p.y >= 0.0f && p.z >= 0.0f && p.x <= d.x - 1 && p.y <= d.y - 1 && p.z <= d.z - 1;
}

} // namespace lao
