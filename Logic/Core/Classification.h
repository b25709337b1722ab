#pragma once
// Per-HU tables sampled once per TF change, shared by the CPU LAO pass and the CPU renderer.
#include "LAOParameters.h"
#include "TransferFunction.h"
#include "Volume.h"
#include "VolumeProperty.h"

#include <glm/glm.hpp>

#include <vector>

namespace lao {

// What the LAO pass needs per HU: transmittance over half a step and the emission c_E (Eq. 6, 8).
struct LAOSample {
  float halfT = 1.0f;       // (1 - alpha)^(Delta / (2 Delta_0)), alpha from the absorption TF if enabled
  glm::vec3 emission{0.0f}; // c_E = gain * strength * color
  LAOSample operator*(float f) const { return {halfT * f, emission * f}; }
  LAOSample operator+(const LAOSample& o) const { return {halfT + o.halfT, emission + o.emission}; }
};

// What the renderer needs per HU: color, opacity (per Delta_0) and emission.
struct RenderSample {
  glm::vec4 colorOpacity{0.0f};
  glm::vec3 emission{0.0f};
  RenderSample operator*(float f) const { return {colorOpacity * f, emission * f}; }
  RenderSample operator+(const RenderSample& o) const {
    return {colorOpacity + o.colorOpacity, emission + o.emission};
  }
};

struct HURange {
  int lo = 0;
  int hi = 0;
};
HURange scalarRange(const Volume& v);

// Delta_0: the length the TF opacities refer to (LAOParameters::opacityUnitDistance, 0 = min spacing).
double opacityUnitDistance(const LAOParameters& p, const Geometry& g);

LookupTable<LAOSample> makeLAOTable(const VolumeProperty& vp, const LAOParameters& p, HURange r, double step,
                                    double unitDistance);
LookupTable<RenderSample> makeRenderTable(const VolumeProperty& vp, const LAOParameters& p, HURange r);

// Per HU from lo to hi plus one spare entry: optical depth -ln(1 - alpha) per Delta_0 of the LAO opacity,
// and c_E. The packed LAO passes (CPU exact, GL) step by variable extents, so they need depth, not halfT.
void laoDepthTables(const VolumeProperty& vp, const LAOParameters& p, int lo, int hi, std::vector<float>* tau,
                    std::vector<glm::vec3>* emission);

// Clip planes of a cropped-mode LAO pass in index space: keep dot(xyz, ijk) + w >= 0 (none in context mode).
std::vector<glm::vec4> laoClipPlanesInIndexSpace(const LAOParameters& p, const Geometry& g);

// Where a point removed by those planes takes its light: its projection onto the kept region (alternating
// projections for several planes), so light stays continuous across a cut face.
glm::vec3 projectToKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk);
// Whether the box of half-width `reach` (index units) around a point meets every kept half-space.
bool nearKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk, float reach);

// Opacity used inside the LAO pass: the absorption TF when enabled, else the main scalar opacity.
double laoOpacity(const VolumeProperty& vp, const LAOParameters& p, double hu);
double emissionStrength(const LAOParameters& p, double hu, glm::dvec3* color);

} // namespace lao
