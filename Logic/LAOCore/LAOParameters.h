#pragma once
// Every LAO setting in one plain object. vtkMRMLLAOParametersNode stores exactly toAttributes(), the CLI's
// JSON file holds the same fields; docs/METHOD.md gives the equations each one enters.
#include "LAOCore/AttributeMap.h"
#include "LAOCore/TransferFunction.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace lao {

// Ray direction sets from subdivided polyhedra (docs/METHOD.md, "Ray directions and weights").
enum class RayFamily {
  TetrahedronVertices,
  OctahedronVertices,
  IcosahedronVertices,
  TetrahedronFaces,
  OctahedronFaces,
  IcosahedronFaces
};
const char* toString(RayFamily f);
RayFamily parseRayFamily(const std::string& s);

// cropped: removed tissue does not occlude (cut faces lit from the open side); context: LAO of the whole
// volume, cut faces keep the occlusion of what was removed.
enum class ClipMode { Cropped, Context };
const char* toString(ClipMode m);
ClipMode parseClipMode(const std::string& s);

// Keeps the half-space dot(p - origin, normal) >= 0 (LPS, mm).
struct ClipPlane {
  glm::dvec3 origin{0.0};
  glm::dvec3 normal{0.0, 0.0, 1.0};
  bool operator==(const ClipPlane& o) const { return origin == o.origin && normal == o.normal; }
};

// Emission (Eq. 8): c_E(s) = gain * strength(HU) * color(HU). (ours) c_E is relative to the volumetric
// light 1/(R-a), i.e. g_A = (1 + c_E) / (R - a): a neighbourhood filled with transparent tissue of
// c_E = 1 adds exactly 1 to A, independently of R.
struct EmissionTF {
  bool enabled = false;
  ColorFunction color;
  ScalarFunction strength; // >= 0
  double gain = 1.0;
  bool operator==(const EmissionTF& o) const {
    return enabled == o.enabled && color == o.color && strength == o.strength && gain == o.gain;
  }
};

// Absorption TF: replaces the opacities alpha_i inside the LAO pass only (Eq. 6); rendering keeps the main
// TF.
struct AbsorptionTF {
  bool enabled = false;
  ScalarFunction opacity; // [0, 1], per opacityUnitDistance like the main TF
  bool operator==(const AbsorptionTF& o) const { return enabled == o.enabled && opacity == o.opacity; }
};

struct LAOParameters {
  static constexpr int Version = 1; // bump when an attribute changes meaning; older versions keep loading

  double radius = 10.0;             // R, mm (Eq. 3)
  double offset = 0.5;              // a, mm: start of each ray, avoids self-occlusion (Eq. 3)
  double stepFactor = 0.5;          // base step Delta = stepFactor * min voxel spacing (Sec. 4.2)
  double opacityUnitDistance = 0.0; // Delta_0, mm, the length TF opacities refer to; 0 = min voxel spacing
  // 20 rays, the icosahedron's face centres: the set closest to 642 directions for every built-in preset
  // among those of about 20 rays; six along the voxel axes do worst on bone (BENCHMARKS.md, "LAO error per
  // preset").
  RayFamily rayFamily = RayFamily::IcosahedronFaces;
  int subdivision = 0; // 1->4 subdivisions of the base polyhedron
  // Directional weights (Eq. 7): w_k proportional to 1 + weightBias * dot(k, weightDirection), normalised
  // to average 1 (ours). weightBias in [0, 1); 0 = uniform ambient light.
  glm::dvec3 weightDirection{0.0, 0.0, 1.0}; // LPS: +z = superior, "light from above"
  double weightBias = 0.0;
  EmissionTF emission;
  AbsorptionTF absorption;
  std::vector<ClipPlane> clipPlanes;
  ClipMode clipMode = ClipMode::Cropped;

  // All four are loops over the field table (ParameterTable.h), where each field is declared once.
  void validate() const; // throws lao::Error naming the field, the value and the accepted range
  AttributeMap toAttributes() const;
  // Missing keys keep base's values (defaults unless given).
  static LAOParameters fromAttributes(const AttributeMap& m, const LAOParameters& base);
  static LAOParameters fromAttributes(const AttributeMap& m) { return fromAttributes(m, LAOParameters{}); }
  bool operator==(const LAOParameters& o) const;
};

} // namespace lao
