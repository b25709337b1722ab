#include "LAOCore/Volume.h"
#include "LAOCore/VolumeSource.h"

#include <algorithm>
#include <cmath>

namespace lao {

void Geometry::validate(const char* what) const {
  for (int a = 0; a < 3; ++a) {
    if (dims[a] <= 0) throw Error(cat(what, ": dimension ", a, " is ", dims[a], ", expected >= 1"));
    if (!(spacing[a] > 0.0) || !std::isfinite(spacing[a]))
      throw Error(cat(what, ": spacing ", a, " is ", spacing[a], " mm, expected a finite value > 0"));
  }
  const glm::dmat3 dtd = glm::transpose(direction) * direction;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(dtd[c][r] - (r == c ? 1.0 : 0.0)) > 1e-4)
        throw Error(
            cat(what, ": direction matrix is not orthonormal (D^T D [", r, "][", c, "] = ", dtd[c][r], ")"));
}

bool Geometry::sameGrid(const Geometry& o, double tol) const {
  if (dims != o.dims) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(spacing[a] - o.spacing[a]) > tol || std::abs(origin[a] - o.origin[a]) > tol) return false;
    for (int b = 0; b < 3; ++b)
      if (std::abs(direction[a][b] - o.direction[a][b]) > tol) return false;
  }
  return true;
}

int sliceSubdivision(const Geometry& g, int requested) {
  if (requested < 0 || requested > 4)
    throw Error(cat("slice subdivision ", requested, ": expected 0 (auto) or 1 to 4"));
  if (requested > 0) return g.dims.z > 1 ? requested : 1;
  const double ratio = g.spacing.z / std::min(g.spacing.x, g.spacing.y);
  if (g.dims.z < 2 || ratio < 1.5) return 1;
  return static_cast<int>(std::clamp(std::lround(ratio), 1L, 4L));
}

Volume subdivideSlices(const Volume& v, int n) {
  if (n < 1) throw Error(cat("slice subdivision ", n, ": expected at least 1"));
  if (n == 1 || v.dims().z < 2) return v;
  Geometry g = v.geometry;
  g.spacing.z /= n;
  g.dims.z = (v.dims().z - 1) * n + 1;
  Volume out(g);
  const std::size_t slice = static_cast<std::size_t>(g.dims.x) * g.dims.y;
  for (int k = 0; k < g.dims.z; ++k) {
    const int k0 = std::min(k / n, v.dims().z - 2), r = k - k0 * n;
    const std::int16_t* a = v.voxels.data() + k0 * slice;
    const std::int16_t* b = a + slice;
    std::int16_t* o = out.voxels.data() + static_cast<std::size_t>(k) * slice;
    // (a (n - r) + b r) / n rounded half away from zero, in integers: the same on every machine.
    for (std::size_t i = 0; i < slice; ++i) {
      const int s = a[i] * (n - r) + b[i] * r;
      o[i] = static_cast<std::int16_t>(s >= 0 ? (2 * s + n) / (2 * n) : -((-2 * s + n) / (2 * n)));
    }
  }
  return out;
}

void VolumeInMemory::readSlices(int z0, int z1, std::int16_t* out) const {
  const glm::ivec3 d = ct_.dims();
  if (z0 < 0 || z1 > d.z || z0 > z1) throw Error(cat("slices [", z0, ", ", z1, ") of ", d.z));
  const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
  std::copy(ct_.voxels.begin() + static_cast<std::ptrdiff_t>(plane * z0),
            ct_.voxels.begin() + static_cast<std::ptrdiff_t>(plane * z1), out);
}

} // namespace lao
