#pragma once
// The set-up every LAO pass derives from its parameters, computed here and nowhere else so that all of them
// discretise identically: the CPU reference (LAOReference), the packed CPU passes (PackedLAO, exact and
// fast, PackedLAOPlan) and the GL passes (GLLAOPass, GLPackedLAOPass: their shaders get M, Delta and the
// tables from it as uniforms and buffers, never recompute them).
#include "LAOCore/Classification.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <glm/glm.hpp>

#include <vector>

namespace lao {

class PackedVolume;

struct LAOSetup {
  // Validates vp and p. g: the grid the rays run on; range: every HU the pass reads (the tables cover it).
  LAOSetup(const Geometry& g, HURange range, const VolumeProperty& vp, const LAOParameters& p);
  // The packed layout's: the pyramid's grid and scalarRange(pyramid).
  LAOSetup(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p);

  Geometry geometry;
  double offset = 0.0, radius = 0.0; // a and R (mm)
  std::vector<glm::dvec3> dirs;      // ray directions k (physical unit vectors, Eq. 7)
  std::vector<double> weights;       // w_k, averaging 1 (Eq. 7)
  // Base sampling grid t_m = a + m Delta, m = 0..M: M equal steps of at most stepFactor x the finest
  // spacing spanning R - a exactly. A full-resolution ray takes M + 1 samples; adaptive rays (Sec. 4.2)
  // take a subset of the same grid.
  int steps = 1;     // M
  double step = 0.0; // Delta = (R - a) / M, mm
  double unit = 1.0; // Delta_0: the length the TF opacities refer to (opacityUnitDistance)
  // Per-HU tables, entry i for HU range.lo + i, plus one spare entry repeating range.hi (a lerp at the top
  // HU reads one past it). The LAO opacity alpha is the absorption TF when enabled, else the main opacity.
  HURange range;
  std::vector<float> halfT;         // (1 - alpha)^(Delta / (2 Delta_0)): half a base step (full resolution)
  std::vector<float> tau;           // -ln(1 - alpha): optical depth per Delta_0 (packed: variable extents)
  std::vector<glm::vec3> emission;  // c_E (Eq. 8)
  bool emissive = false;            // some c_E is non-zero
  std::vector<glm::vec4> clipIndex; // cropped mode: the kept half-spaces dot(xyz, ijk) + w >= 0

  int samplesPerRay() const { return steps + 1; }
  // l_i = s_i / (R - a) of an interior full-resolution sample (s_i = Delta); the two end samples get half.
  float lightPerStep() const { return static_cast<float>(step / (radius - offset)); }
  // Whether `other` traces the same rays with the same sampling and kernel (emission on or off), so that a
  // pass may take it by a region update (LightRegion.h); *why says what differs.
  bool sameRays(const LAOSetup& other, const char** why) const;
  // Direction k as a step in index units per mm.
  glm::dvec3 indexDirection(int k) const { return geometry.physicalToIndexVector(dirs[k]); }
};

} // namespace lao
