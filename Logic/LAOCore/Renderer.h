#pragma once
// CPU front-to-back ray caster (Eq. 1, 2) with LAO incident light as the ambient term. The reference the
// GL render pass is compared against.
#include "LAOCore/Camera.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/MultiresConstants.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <cstdint>
#include <string>

namespace lao {

// The values are the GL ray caster's `shading` uniform (MultiresConstants.h).
enum class Shading {
  None = LAO_SHADING_NONE,
  LAO = LAO_SHADING_LAO,
  Phong = LAO_SHADING_PHONG,
  LAOPhong = LAO_SHADING_LAO_PHONG
};
Shading parseShading(const std::string& s);
const char* toString(Shading s);

struct RenderSettings {
  int width = 512;
  int height = 512;
  Shading shading = Shading::LAO;
  double stepFactor = 0.5;    // sample distance = stepFactor * min voxel spacing
  glm::dvec3 background{0.0}; // RGB in [0, 1]
  bool emission = true;       // add c_E in the rendering pass too (Eq. 8, "full effect")
  // Scales the LAO incident light. (ours) 2 by default: a flat open surface has A close to 1/2 (half its
  // sphere is tissue), so it then shows its TF color, and cavities stay darker.
  double exposure = 2.0;
  double terminationOpacity = 0.995; // early ray termination
  // (ours) The light read at a sample: quadratic = the mean of 8 trilinear reads at +-1/2 voxel per axis,
  // the quadratic B-spline of the light grid (C1, support 3 voxels). The light varies steeply across a
  // surface, so a trilinear read shows where the surface falls between voxel planes: rings on curved
  // surfaces and, on 1.5-3 mm slices, stripes at the slice period (docs/METHOD.md, "Light reconstruction").
  // The quadratic read cuts both about 3x; linear is the paper's.
  bool quadraticLight = true;
  // (ours) Each pixel's samples start a hashed fraction of a step along its ray (renderJitter), so the
  // sample planes of neighbouring pixels differ: fine noise instead of wood-grain rings on surfaces.
  bool jitter = true;
  unsigned threads = 0; // 0 = all cores
  void validate() const;
};

struct RenderStats {
  double samples = 0.0; // volume samples taken
};

// `light` may be null when shading uses no LAO; otherwise it must share the volume's grid. Clip planes
// come from params (the removed side is never drawn); params.clipMode only matters for the LAO pass.
// The fraction of a step in [0, 1) pixel (x, y) starts its samples at: an integer hash, the same on the CPU
// and in the GL ray caster (raycast.comp, renderJitter).
inline float renderJitter(int x, int y) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x9E3779B1u ^ static_cast<std::uint32_t>(y) * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  h ^= h >> 15;
  return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);
}

RGBImage renderVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& params,
                      const LightVolume* light, const Camera& camera, const RenderSettings& settings,
                      RenderStats* stats = nullptr);

} // namespace lao
