#include "LAOCore/Halo.h"

#include <cmath>

namespace lao {

std::size_t IndexBox::voxelCount() const {
  if (empty()) return 0;
  const glm::ivec3 d = dims();
  return static_cast<std::size_t>(d.x) * static_cast<std::size_t>(d.y) * static_cast<std::size_t>(d.z);
}

IndexBox IndexBox::grown(const glm::ivec3& by, const IndexBox& within) const {
  return {glm::max(lo - by, within.lo), glm::min(hi + by, within.hi)};
}

glm::ivec3 haloVoxels(const Geometry& g, const LAOParameters& p) {
  glm::ivec3 h;
  for (int a = 0; a < 3; ++a) h[a] = static_cast<int>(std::ceil(p.radius / g.spacing[a] - 1e-9)) + 1;
  return h;
}

namespace {
template <typename T> Image<T> copyBox(const Image<T>& v, const glm::ivec3& at, const IndexBox& box) {
  Geometry g = v.geometry;
  g.dims = box.dims();
  g.origin = v.geometry.indexToPhysical(glm::dvec3(box.lo - at));
  Image<T> out(g);
  const std::size_t row = static_cast<std::size_t>(g.dims.x);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j) {
      const glm::ivec3 src = box.lo - at + glm::ivec3(0, j, k);
      const T* from = &v.at(src.x, src.y, src.z);
      std::copy(from, from + row, &out.at(0, j, k));
    }
  return out;
}
} // namespace

Volume extractBox(const Volume& v, const IndexBox& box) {
  return copyBox(v, glm::ivec3(0), box);
}

LightVolume extractBox(const LightVolume& light, const IndexBox& from, const IndexBox& box) {
  return copyBox(light, from.lo, box);
}

} // namespace lao
