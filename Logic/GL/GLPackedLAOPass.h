#pragma once
// The LAO pass on the GPU over the packed multiresolution layout (LAO-method.md, Sec. 4.1-4.2): the atlas,
// forward index, reverse index and block constants uploaded as PackedVolume lays them out (R16I, RGBA16UI,
// RGBA16UI, R16I), up to LAO_MAX_DIRECTIONS_PER_DISPATCH directions per dispatch over the atlas texels (and
// over the blocks that are not in the atlas), summed in float and stored by Eq. 9 into RGBA16F images of
// the atlas and block-grid sizes (8 bytes per texel, as LODSelection budgets). Same equations as
// PackedLAO's exact method; needs a current OpenGL >= 4.3 core context.
#include "GLObjects.h"
#include "GLVolumeTextures.h"
#include "LAOParameters.h"
#include "PackedVolume.h"
#include "VolumeProperty.h"

#include <memory>
#include <vector>

namespace lao::gl {

class GLPackedLAOPass {
public:
  // On textures shared with other passes (they must outlive this pass): uploads only the LAO tables.
  GLPackedLAOPass(const GLPackedTextures& textures, const VolumeProperty& vp, const LAOParameters& p);
  // Uploading its own copy of pv's textures.
  GLPackedLAOPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p);

  int directionCount() const { return static_cast<int>(dirs_.size()); }
  int directionsDone() const { return done_; }
  void addDirections(int n);
  void computeAll() { addDirections(directionCount() - done_); }
  int step(double seconds);
  // Light per atlas texel (atlas layout) and per block (meaningful for blocks not in the atlas).
  void download(std::vector<glm::vec3>* atlasLight, std::vector<glm::vec3>* blockLight) const;
  GLuint atlasLightTexture() const { return atlasLight_.id(); }
  GLuint blockLightTexture() const { return blockLight_.id(); }

private:
  GLPackedLAOPass(std::unique_ptr<GLPackedTextures> owned, const VolumeProperty& vp, const LAOParameters& p);
  std::unique_ptr<GLPackedTextures> owned_;
  const GLPackedTextures* tex_;
  const PackedVolume& pv_;
  LAOParameters params_;
  std::vector<glm::dvec3> dirs_;
  std::vector<double> weights_;
  double step_ = 0.0, unit_ = 1.0;
  int huLo_ = 0, tableSize_ = 0;
  std::vector<glm::vec4> clip_;
  Program program_;
  Texture atlasLight_, blockLight_;
  Buffer tau_, emission_, directions_;
  int done_ = 0;
};

} // namespace lao::gl
