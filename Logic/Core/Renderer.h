#pragma once
// CPU front-to-back ray caster (Eq. 1, 2) with LAO incident light as the ambient term. The reference the
// GL render pass is compared against.
#include "Camera.h"
#include "LAOParameters.h"
#include "MultiresConstants.h"
#include "RGBImage.h"
#include "Volume.h"
#include "VolumeProperty.h"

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
  unsigned threads = 0;              // 0 = all cores
  void validate() const;
};

struct RenderStats {
  double samples = 0.0; // volume samples taken
};

// `light` may be null when shading uses no LAO; otherwise it must share the volume's grid. Clip planes
// come from params (the removed side is never drawn); params.clipMode only matters for the LAO pass.
RGBImage renderVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& params,
                      const LightVolume* light, const Camera& camera, const RenderSettings& settings,
                      RenderStats* stats = nullptr);

} // namespace lao
