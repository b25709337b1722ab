#pragma once
// The LAO pass on the GPU over the full-resolution volume (Eq. 3-9), progressive: one direction per
// dispatch, accumulated by Eq. 9 in an RGBA32F 3D image so a partial result is always usable. Needs a
// current OpenGL >= 4.3 core context (checked). Same set-up (LAOSetup: M, Delta, tables, clip planes) and
// equations as lao::LAOReference. Progressive scheduling is the caller's (lao::Pipeline).
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"
#include "LAOGL/GLObjects.h"
#include "LAOGL/GLProgram.h"
#include "LAOGL/GLVolumeTextures.h"

#include <glm/glm.hpp>

#include <memory>
#include <vector>

namespace lao::gl {

class GLLAOPass {
public:
  // On textures shared with other passes (they must outlive this pass): uploads only the LAO tables.
  GLLAOPass(const GLVolumeTexture& ct, const VolumeProperty& vp, const LAOParameters& p);
  // Uploading its own copy of ct.
  GLLAOPass(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p);

  int directionCount() const { return static_cast<int>(setup_.dirs.size()); }
  int directionsDone() const { return done_; }
  // Dispatches the next n directions (each followed by a commented memory barrier); n is clamped to the
  // directions left.
  void addDirections(int n);
  void computeAll() { addDirections(directionCount() - done_); }
  LightVolume download() const;
  GLuint lightTexture() const { return light_.id(); }
  double raySamplesPerDirection() const; // upper bound: voxels x samples per ray (M + 1)
  const LAOSetup& setup() const { return setup_; }

private:
  GLLAOPass(std::unique_ptr<GLVolumeTexture> owned, const VolumeProperty& vp, const LAOParameters& p);
  std::unique_ptr<GLVolumeTexture> owned_;
  const GLVolumeTexture* ct_;
  LAOSetup setup_;
  GLProgram program_;
  Texture light_;
  Buffer halfT_, emission_;
  int done_ = 0;
};

} // namespace lao::gl
