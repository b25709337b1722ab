#include "Volume.h"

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

} // namespace lao
