#pragma once
// The LAO pass on the GPU over the packed multiresolution layout (docs/METHOD.md, Sec. 4.1-4.2): the atlas,
// forward index, reverse index and block constants uploaded as PackedVolume lays them out (R16I, RGBA16UI,
// RGBA16UI, R16I), up to LAO_MAX_DIRECTIONS_PER_DISPATCH directions per dispatch over the atlas texels (and
// over the blocks that are not in the atlas), summed in float and stored by Eq. 9 into RGBA16F images of
// the atlas and block-grid sizes (8 bytes per texel, as LODSelection budgets). Same set-up (LAOSetup: M,
// Delta, tables, clip planes, as uniforms and buffers) and equations as PackedLAO's exact method; needs a
// current OpenGL >= 4.3 core context. Progressive scheduling is the caller's (lao::Pipeline).
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/VolumeProperty.h"
#include "LAOGL/GLObjects.h"
#include "LAOGL/GLProgram.h"
#include "LAOGL/GLVolumeTextures.h"

#include <memory>
#include <vector>

namespace lao::gl {

class GLPackedLAOPass {
public:
  // On textures shared with other passes (they must outlive this pass): uploads only the LAO tables.
  GLPackedLAOPass(const GLPackedTextures& textures, const VolumeProperty& vp, const LAOParameters& p);
  // Uploading its own copy of pv's textures.
  GLPackedLAOPass(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p);

  int directionCount() const { return static_cast<int>(setup_.dirs.size()); }
  int directionsDone() const { return done_; }
  // The next n directions (clamped to those left), LAO_MAX_DIRECTIONS_PER_DISPATCH per dispatch.
  void addDirections(int n);
  void computeAll() { addDirections(directionCount() - done_); }
  const LAOSetup& setup() const { return setup_; }
  // Light per atlas texel (atlas layout) and per block (meaningful for blocks not in the atlas).
  void download(std::vector<glm::vec3>* atlasLight, std::vector<glm::vec3>* blockLight) const;
  // The light atlas in the textures' parts (GLPackedTextures::atlasParts()).
  GLuint atlasLightTexture(int part = 0) const { return atlasLight_.at(static_cast<std::size_t>(part)).id(); }
  GLuint blockLightTexture() const { return blockLight_.id(); }

  // ---- region updates (docs/METHOD.md, "Re-lighting a region") ----
  // Takes the tables and clip planes of (vp, p): the same packed volume, rays and sampling (the caller
  // checks).
  void takeState(const VolumeProperty& vp, const LAOParameters& p);
  // Work-group tiles (LAO_LAO_GROUP_X x _Y x _Z, x fastest) of the atlas and of the block grid.
  glm::ivec3 atlasTiles() const;
  glm::ivec3 blockTiles() const;
  // Queues the flagged tiles of both (merged with those still queued): their light restarts at 1 and
  // relightStep() replays the pass's own dispatches (the same direction groups) on them. Returns the
  // texels and blocks queued.
  std::size_t queueTiles(const std::vector<std::uint8_t>& atlasFlags,
                         const std::vector<std::uint8_t>& blockFlags);
  void relightStep(int n); // n dispatches of the replay
  int relightPending() const { return replay_ < 0 ? 0 : static_cast<int>(history_.size()) - replay_; }
  std::size_t relightPoints() const { return queuedPoints_; }

private:
  GLPackedLAOPass(std::unique_ptr<GLPackedTextures> owned, const VolumeProperty& vp, const LAOParameters& p);
  std::unique_ptr<GLPackedTextures> owned_;
  const GLPackedTextures* tex_;
  const PackedVolume& pv_;
  LAOSetup setup_;
  GLProgram program_;
  std::vector<Texture> atlasLight_;
  Texture blockLight_;
  Buffer tau_, emission_, directions_;
  int done_ = 0;
  struct Queue { // a region update's tiles of one dispatch mode
    std::vector<std::uint8_t> flags;
    Buffer list;
    int count = 0;
  };
  void uploadTables();
  void bindProgram() const;
  void dispatch(int k0, int count, int tileMode) const; // both modes, Eq. 9 over directions k0 .. k0+count-1
  void dispatchMode(int mode, const glm::ivec3& size, int tileMode, const Queue& q) const;
  std::size_t queue(Queue& q, const std::vector<std::uint8_t>& flags, const glm::ivec3& size);
  std::vector<std::pair<int, int>> history_; // the dispatches so far (k0, directions)
  Queue atlasQueue_, blockQueue_;
  int replay_ = -1; // the next dispatch of history_ to replay (-1: none)
  std::size_t queuedPoints_ = 0;
};

} // namespace lao::gl
