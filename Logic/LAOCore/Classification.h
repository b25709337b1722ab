#pragma once
// Per-HU classification shared by the LAO passes (their tables: LAOSetup.h) and the renderers (their table
// here), the HU ranges the tables cover, and the clip planes in index space.
#include "LAOCore/LAOParameters.h"
#include "LAOCore/TransferFunction.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <glm/glm.hpp>

#include <vector>

namespace lao {

class VolumeSource;

class BlockPyramid;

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
// Every HU a pass can read: the voxels' [min, max], or the pyramid's (the union of its blocks' [min, max],
// which bounds the atlas, the block values and the interblock blend of the packed layout).
HURange scalarRange(const Volume& v);
HURange scalarRange(const BlockPyramid& pyramid);

// Delta_0: the length the TF opacities refer to (LAOParameters::opacityUnitDistance, 0 = min spacing).
double opacityUnitDistance(const LAOParameters& p, const Geometry& g);

LookupTable<RenderSample> makeRenderTable(const VolumeProperty& vp, const LAOParameters& p, HURange r);

// Clip planes of a cropped-mode LAO pass in index space: keep dot(xyz, ijk) + w >= 0 (none in context mode).
std::vector<glm::vec4> laoClipPlanesInIndexSpace(const LAOParameters& p, const Geometry& g);

// Whether a point lies outside some kept half-space of those planes (removed).
bool removedByClip(const std::vector<glm::vec4>& planes, const glm::vec3& ijk);
// Where a point removed by those planes takes its light: its projection onto the kept region (alternating
// projections for several planes), so light stays continuous across a cut face. The GPU's copies of these
// three are Resources/Shaders/clip_planes.glsl, fed the same planes (GLTests holds them together).
glm::vec3 projectToKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk);
// Whether the box of half-width `reach` (index units) around a point meets every kept half-space.
bool nearKept(const std::vector<glm::vec4>& planes, const glm::vec3& ijk, float reach);

// Opacity used inside the LAO pass: the absorption TF when enabled, else the main scalar opacity.
double laoOpacity(const VolumeProperty& vp, const LAOParameters& p, double hu);
double emissionStrength(const LAOParameters& p, double hu, glm::dvec3* color);

// The index box [lo, hi] of the voxels the main TF shows (opacity above `threshold`): what a camera reset
// frames. False (lo, hi untouched) when no voxel is visible.
bool visibleIndexBox(const Volume& v, const VolumeProperty& vp, glm::ivec3* lo, glm::ivec3* hi,
                     double threshold = 0.01);
// The same over a volume read slab by slab (16 slices at a time).
bool visibleIndexBox(const VolumeSource& v, const VolumeProperty& vp, glm::ivec3* lo, glm::ivec3* hi,
                     double threshold = 0.01);

} // namespace lao
