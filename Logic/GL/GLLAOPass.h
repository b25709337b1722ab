#pragma once
// The LAO pass on the GPU over the full-resolution volume (Eq. 3-9), progressive: one direction per
// dispatch, accumulated by Eq. 9 in an RGBA32F 3D image so a partial result is always usable. Needs a
// current OpenGL >= 4.3 core context (checked). Same parameters and equations as lao::LAOReference.
#include "GLObjects.h"
#include "GLVolumeTextures.h"
#include "LAOParameters.h"
#include "Volume.h"
#include "VolumeProperty.h"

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

  int directionCount() const { return static_cast<int>(dirs_.size()); }
  int directionsDone() const { return done_; }
  // Dispatches the next n directions (each followed by a commented memory barrier).
  void addDirections(int n);
  void computeAll() { addDirections(directionCount() - done_); }
  // As many directions as fit in `seconds` (at least one); returns how many ran.
  int step(double seconds);
  // Starts over at zero directions (after a TF or clip change the caller builds a new pass instead).
  void restart() { done_ = 0; }
  LightVolume download() const;
  GLuint lightTexture() const { return light_.id(); }
  double raySamplesPerDirection() const; // upper bound: voxels x M

private:
  GLLAOPass(std::unique_ptr<GLVolumeTexture> owned, const VolumeProperty& vp, const LAOParameters& p);
  std::unique_ptr<GLVolumeTexture> owned_;
  const GLVolumeTexture* ct_;
  Geometry geometry_;
  LAOParameters params_;
  std::vector<glm::dvec3> dirs_;
  std::vector<double> weights_;
  double step_ = 0.0;
  int samples_ = 0;
  int huLo_ = 0;
  std::vector<glm::vec4> clip_;
  Program program_;
  Texture light_;
  Buffer halfT_, emission_;
  int done_ = 0;
};

} // namespace lao::gl
