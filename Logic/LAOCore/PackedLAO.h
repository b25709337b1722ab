#pragma once
// LAO on the packed multiresolution layout (docs/METHOD.md, "Packed LAO"): one incident-light value per
// atlas texel (the light atlas has the CT atlas' layout, so LOD selection reduces LAO work directly) and
// one per empty block (at its centre). Rays sample the interblock-interpolated field with adaptive steps.
#include "LAOCore/AdaptiveSampling.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/VolumeProperty.h"

#include <array>
#include <limits>
#include <memory>
#include <vector>

namespace lao {

// How the packed LAO samples its rays:
//  Exact: the interblock-interpolated field at every sample, adaptive steps (Sec. 4.2): the reference the
//         GL pass follows; slow on the CPU (an 8-block blend per sample).
//  Fast:  the field reconstructed on the CT grid where the rays read it, then the row-coherent reference
//         kernel with base steps over the texel rows of each block (texels of a row are 2^L voxels apart,
//         so they share trilinear weights), for the texels a visible cell can read (PackedLAOPlan.h).
enum class PackedLAOMethod { Exact, Fast };

// A block whose light comes from a 9^3 grid of points 2 voxels apart (LightLOD). Points on its far planes
// may live in a gridded neighbour's grid: grids[k] is the start (in the grid light, (z * 9 + y) * 9 + x) of
// the grid holding the points whose far-plane pattern is k (x = 8: 1, y = 8: 2, z = 8: 4), grids[0] its own;
// a point's place there has those coordinates set to 0. `texels` (x + 16 y + 256 z) are the texels it fills.
struct LightLODBlock {
  int block = 0;
  std::array<std::size_t, 8> grids{};
  std::vector<std::uint16_t> texels;
};

class PackedLAO {
public:
  // pv (and its pyramid) must outlive this object.
  PackedLAO(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p,
            PackedLAOMethod method = PackedLAOMethod::Fast, LightLOD lightLOD = {});
  ~PackedLAO();

  int directionCount() const { return static_cast<int>(setup_.dirs.size()); }
  int directionsDone() const { return done_; }
  // Eq. 9 over the next n directions; false when cancelled (result unchanged). opt.skipEmpty is ignored:
  // LOD selection already dropped the empty blocks.
  bool addDirections(int n, const LAOComputeOptions& opt = {});
  bool computeAll(const LAOComputeOptions& opt = {}) { return addDirections(directionCount() - done_, opt); }

  const std::vector<glm::vec3>& atlasLight() const { return atlasLight_; } // atlas layout
  const std::vector<glm::vec3>& blockLight() const { return blockLight_; } // per block (empty blocks)
  double raySamples() const { return samples_; }
  // Per slot (atlas texels, then blocks): 1 where the pass computes light; the others keep 1
  // (PackedLAOPlan.h).
  std::vector<std::uint8_t> computedMask() const;
  // Points traced: needed texels, or light-LOD grid points in their blocks.
  std::size_t texelCount() const { return points_; }
  std::size_t lightBytes() const; // the light in the packed layout (not the engine's working set)
  int lightLODBlocks() const { return static_cast<int>(coarse_.size()); } // blocks with light on the 9^3 grid

  // ---- re-lighting a region (LightRegion.h; the fast method without light LOD) ----
  // As LAOReference's: the same rays and sampling, the same kernel, the same main TF (with auto LOD the main
  // TF reselects the LOD); `why` says what differs.
  bool canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const;
  // Plans the new state, keeps the light of the points out of reach of the change and queues the others
  // (merged with a region still queued), which show light 1 until replayed. Returns the points queued.
  std::size_t beginRelight(const VolumeProperty& vp, const LAOParameters& p);
  bool relightStep(int chunks, const LAOComputeOptions& opt = {});
  int relightPending() const { return engine_ ? engine_->relightPending() : 0; }
  std::size_t relightPoints() const { return relightPoints_; }
  long lightVersion() const { return lightVersion_; }

  const LAOSetup& setup() const { return setup_; }
  // A_k (Eq. 6 with Eq. 8) at a voxel position for one direction, on the packed field with adaptive steps.
  glm::vec3 directionalLight(const glm::vec3& voxel, int direction, long* samples = nullptr) const;
  // The light volume resampled on the CT grid (interblock interpolation), e.g. for NRRD output.
  LightVolume toLightVolume() const;

private:
  struct Item {
    glm::vec3 voxel;
    std::size_t slot; // atlas texel index, or atlas size + block index for an empty block
  };
  const PackedVolume& pv_;
  LAOSetup setup_; // M, Delta, Delta_0, directions, tables (tau, c_E) and clip planes
  std::vector<Item> items_;
  std::vector<glm::vec3> atlasLight_, blockLight_;
  PackedLAOMethod method_;
  std::unique_ptr<LAOReference> engine_; // Fast: row kernel over the texel rows; released once complete
  std::size_t points_ = 0;               // points traced (the engine's, or the exact method's items)
  std::vector<std::pair<std::size_t, int>> runSlots_; // Fast: the engine's points as (first slot, count)
  std::vector<LightLODBlock> coarse_;                 // Fast with light LOD: blocks interpolated from grids
  std::vector<glm::vec3> gridLight_;                  // their 9^3 grid points
  void interpolateCoarseLight();
  void copyEngineLight(); // the engine's points to their slots
  int done_ = 0;
  double samples_ = 0.0;
  VolumeProperty vp_;
  LightLOD lightLOD_;
  std::vector<std::pair<int, int>> history_; // the direction steps taken (k0, n): a re-light replays them
  std::vector<std::uint8_t> pendingRegion_;  // voxels of a region update not yet replayed to the end
  bool pendingClip_ = false;                 // it moved clip planes (its projected points are queued)
  std::size_t relightPoints_ = 0;
  long lightVersion_ = 0;
};

// Renders the packed volume with its light: the CPU renderer's shading, with adaptive sampling (steps follow
// block levels) and empty-block skipping. The field is the interblock interpolation. A CPU strategy (the GL
// pass samples the atlas): it is reconstructed at full resolution where samples read it, the non-empty
// blocks and their neighbours, into brick caches (BrickCache.h: 2 B a voxel of those blocks for the CT,
// 12 B for the light), as far as cacheBytes allows: the CT's first, then the light's. A field without a
// cache is blended per sample (about 5x slower a frame, no memory). One renderer per LOD (TF);
// updateLight() after each progressive LAO step refreshes the light in place.
class PackedRenderer {
public:
  // light may be null (no LAO shading until updateLight()).
  PackedRenderer(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& params,
                 const PackedLAO* light, std::size_t cacheBytes = std::numeric_limits<std::size_t>::max());
  void updateLight(const PackedLAO& light) { updateLight(light.atlasLight(), light.blockLight()); }
  // A light in the packed layout: per atlas texel and per block. Without a light cache the vectors are read
  // at every frame: they must stay alive and unchanged until the next updateLight().
  void updateLight(const std::vector<glm::vec3>& atlasLight, const std::vector<glm::vec3>& blockLight);
  RGBImage render(const Camera& camera, const RenderSettings& settings, RenderStats* stats = nullptr) const;
  // After a region update: the clip planes and emission the frames use (the caches do not depend on them).
  void setParameters(const LAOParameters& params);
  const LAOParameters& parameters() const { return params_; }
  bool cachesCT() const { return huCached_; }
  bool cachesLight() const { return lightCached_; }
  std::size_t cacheBytes() const { return hu_.bytes() + lightCache_.bytes(); }
  // What the caches of the blocks samples read would take (before any is made).
  std::size_t cacheBytesWanted(bool light) const;

private:
  const PackedVolume& pv_;
  VolumeProperty vp_;
  LAOParameters params_;
  bool hasLight_ = false, huCached_ = false, lightCached_ = false;
  std::vector<std::uint8_t> read_; // blocks whose voxels samples read
  std::size_t readBlocks_ = 0;
  BrickCache<std::int16_t> hu_;
  BrickCache<glm::vec3> lightCache_;
  const std::vector<glm::vec3>*atlasLight_ = nullptr, *blockLight_ = nullptr; // no light cache: read these
};

// One frame; exact = blend the 8 blocks at every sample instead of reading the reconstructed caches.
RGBImage renderPacked(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& params,
                      const PackedLAO* light, const Camera& camera, const RenderSettings& settings,
                      RenderStats* stats = nullptr, bool exact = false);

} // namespace lao
