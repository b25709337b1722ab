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

  // ---- region updates (docs/METHOD.md, "Re-lighting a region") ----
  // Takes the tables and clip planes of (vp, p): the same grid, rays and sampling (the caller checks).
  void takeState(const VolumeProperty& vp, const LAOParameters& p);
  // Work-group tiles of the grid (LAO_LAO_GROUP_X x _Y x _Z voxels, x fastest), as queueTiles() takes them.
  glm::ivec3 tileCounts() const;
  // Queues the flagged tiles (merged with those still queued): their light restarts at 1 (zero directions)
  // and relightStep() replays directions 0 .. k-1 on them with the same dispatch, so they get a full pass's
  // light of the current state. Returns the voxels queued.
  std::size_t queueTiles(const std::vector<std::uint8_t>& flags);
  void relightStep(int n);                                                 // n directions of the replay
  int relightPending() const { return replay_ < 0 ? 0 : done_ - replay_; } // directions left to replay
  std::size_t relightVoxels() const { return queuedVoxels_; }

private:
  GLLAOPass(std::unique_ptr<GLVolumeTexture> owned, const VolumeProperty& vp, const LAOParameters& p);
  std::unique_ptr<GLVolumeTexture> owned_;
  const GLVolumeTexture* ct_;
  LAOSetup setup_;
  GLProgram program_;
  Texture light_;
  Buffer halfT_, emission_;
  int done_ = 0;
  void uploadTables();
  void bindProgram() const;
  void dispatch(int direction, int k, int tileMode) const; // direction's A_k, Eq. 9 as the k-th
  std::vector<std::uint8_t> queued_;                       // per tile, while a replay is pending
  Buffer tiles_;
  int tileCount_ = 0, replay_ = -1; // the next direction to replay (-1: none)
  std::size_t queuedVoxels_ = 0;
};

} // namespace lao::gl
