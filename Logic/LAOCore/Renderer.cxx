#include "LAOCore/Renderer.h"

#include "LAOCore/RendererCore.h"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace lao {

void RenderSettings::validate() const {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw Error(cat("image size ", width, "x", height, ": expected 1 to 16384 pixels per side"));
  if (!(stepFactor >= 0.01 && stepFactor <= 4.0))
    throw Error(cat("render stepFactor ", stepFactor, ": expected [0.01, 4]"));
  if (!(exposure > 0.0 && exposure <= 100.0)) throw Error(cat("exposure ", exposure, ": expected (0, 100]"));
  if (!(terminationOpacity > 0.0 && terminationOpacity <= 1.0))
    throw Error(cat("terminationOpacity ", terminationOpacity, ": expected (0, 1]"));
}

RGBImage renderVolume(const Volume& ct, const VolumeProperty& vp, const LAOParameters& params,
                      const LightVolume* light, const Camera& camera, const RenderSettings& s,
                      RenderStats* stats) {
  const Geometry& g = ct.geometry;
  g.validate("render input volume");
  vp.validate();
  params.validate();
  camera.validate();
  s.validate();
  const glm::ivec3 d = ct.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2)
    throw Error(
        cat("render input volume is ", d.x, "x", d.y, "x", d.z, ": expected at least 2 voxels per axis"));
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  if (useLAO && (!light || !light->geometry.sameGrid(g) || light->voxels.size() != ct.voxels.size()))
    throw Error(cat("shading '", toString(s.shading), "' needs an LAO light volume on the CT grid (",
                    light ? "the given one has another grid" : "none given", ")"));

  const RenderContext ctx(g, vp, params, scalarRange(ct), s);
  return renderWith(FullResSource{ct, light}, g, ctx, camera, s, stats);
}

} // namespace lao
