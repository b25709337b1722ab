#include "LAOCore/RayDirections.h"

#include "LAOCore/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace lao {

namespace {
struct Mesh {
  std::vector<glm::dvec3> v;
  std::vector<std::array<int, 3>> f;
};

Mesh basePolyhedron(RayFamily family) {
  Mesh m;
  switch (family) {
  case RayFamily::TetrahedronVertices:
  case RayFamily::TetrahedronFaces:
    m.v = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    m.f = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    break;
  case RayFamily::OctahedronVertices:
  case RayFamily::OctahedronFaces:
    m.v = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    m.f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
    break;
  case RayFamily::IcosahedronVertices:
  case RayFamily::IcosahedronFaces: {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    m.v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
           {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    m.f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
           {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    break;
  }
  }
  for (glm::dvec3& p : m.v) p = glm::normalize(p);
  return m;
}

// 1->4 split: each edge gets its (re-normalised) midpoint, shared between the two faces.
Mesh subdivide(const Mesh& in) {
  Mesh out{in.v, {}};
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    out.v.push_back(glm::normalize(in.v[a] + in.v[b]));
    return mid[key] = static_cast<int>(out.v.size()) - 1;
  };
  for (const auto& f : in.f) {
    const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
    out.f.push_back({f[0], ab, ca});
    out.f.push_back({ab, f[1], bc});
    out.f.push_back({ca, bc, f[2]});
    out.f.push_back({ab, bc, ca});
  }
  return out;
}

bool isFaceFamily(RayFamily f) {
  return f == RayFamily::TetrahedronFaces || f == RayFamily::OctahedronFaces ||
         f == RayFamily::IcosahedronFaces;
}
} // namespace

std::vector<glm::dvec3> rayDirections(RayFamily family, int level) {
  if (level < 0 || level > 4)
    throw Error(cat("ray direction subdivision level ", level, ": expected 0 to 4"));
  Mesh m = basePolyhedron(family);
  for (int i = 0; i < level; ++i) m = subdivide(m);
  if (!isFaceFamily(family)) return m.v;
  std::vector<glm::dvec3> centres;
  centres.reserve(m.f.size());
  for (const auto& f : m.f) centres.push_back(glm::normalize(m.v[f[0]] + m.v[f[1]] + m.v[f[2]]));
  return centres;
}

std::vector<double> directionalWeights(const std::vector<glm::dvec3>& dirs, const glm::dvec3& direction,
                                       double bias) {
  std::vector<double> w(dirs.size(), 1.0);
  if (bias == 0.0 || dirs.empty()) return w;
  const glm::dvec3 d = glm::normalize(direction);
  double sum = 0.0;
  for (std::size_t k = 0; k < dirs.size(); ++k) sum += w[k] = 1.0 + bias * glm::dot(dirs[k], d);
  for (double& x : w) x *= static_cast<double>(dirs.size()) / sum;
  return w;
}

} // namespace lao
