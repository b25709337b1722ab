#pragma once
// Near-uniform ray directions from subdivided polyhedra (Tarini et al.) and the directional weights w_k of
// Eq. 7 (docs/METHOD.md, "Ray directions and weights").
#include "LAOCore/LAOParameters.h"

#include <glm/glm.hpp>

#include <vector>

namespace lao {

// Unit vectors; level = number of 1->4 subdivisions. Vertex counts: tetra 4,10,34,130; octa 6,18,66,258;
// icosa 12,42,162,642. Face-centre counts: tetra 4,16,64...; octa 8,32,128...; icosa 20,80,320...
std::vector<glm::dvec3> rayDirections(RayFamily family, int level);

// w_k proportional to 1 + bias * dot(k, direction), normalised to average 1 (Eq. 7, ours).
std::vector<double> directionalWeights(const std::vector<glm::dvec3>& dirs, const glm::dvec3& direction,
                                       double bias);

} // namespace lao
