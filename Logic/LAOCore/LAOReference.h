#pragma once
// CPU reference of Local Ambient Occlusion on the full-resolution volume (docs/METHOD.md, Eq. 3-9).
// It is the ground truth the multiresolution and GL paths are tested against, so it favours exactness:
// double-precision setup, float accumulation, no approximations beyond the stated discretisation.
#include "LAOCore/Classification.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LAOSetup.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <atomic>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

namespace lao {

struct LAOComputeOptions {
  unsigned threads = 0;                      // 0 = all cores
  bool skipEmpty = true;                     // skip voxels that no visible cell touches (see .cxx)
  std::function<void(double)> progress;      // fraction done in [0, 1], called from the calling thread
  const std::atomic<bool>* cancel = nullptr; // set to stop; the result then stays at the previous step
};

// Per voxel (i fastest): 1 where the renderer can read the voxel's light, i.e. some HU within the 3x3x3
// neighbourhood's [min, max] has non-zero opacity under vp. Voxels outside it need no LAO.
std::vector<std::uint8_t> visibleVoxels(const Volume& ct, const VolumeProperty& vp);

// A scalar field on a CT grid with one replicated voxel on every side: the layout the row kernel reads (the
// far corner of a cell on the last plane and float rounding at the faces stay inside the buffer). Storage
// starts zero and untouched, so a caller may fill only the part its rays read (the packed fast path).
class PaddedField {
public:
  PaddedField() = default;
  // Zero-filled; range must bound every value that will be stored (it sizes the LAO tables).
  PaddedField(const Geometry& g, HURange range);
  explicit PaddedField(const Volume& ct); // ct with replicated borders

  const Geometry& geometry() const { return geometry_; }
  HURange range() const { return range_; }
  // Voxel (x, y, z), each in -1..dims: the padding layer is -1 and dims.
  std::size_t index(int x, int y, int z) const {
    const std::size_t px = static_cast<std::size_t>(geometry_.dims.x) + 2,
                      py = static_cast<std::size_t>(geometry_.dims.y) + 2;
    return (static_cast<std::size_t>(z + 1) * py + static_cast<std::size_t>(y + 1)) * px +
           static_cast<std::size_t>(x + 1);
  }
  static constexpr std::size_t kSlack = 16; // elements after the padded volume: the row kernel's vector reads
  std::int16_t* data() { return voxels_.get(); }
  const std::int16_t* data() const { return voxels_.get(); }
  // Sets the padding layer to the nearest voxel (replicated border).
  void replicateBorder();

private:
  struct Free {
    void operator()(std::int16_t* p) const { std::free(p); }
  };
  Geometry geometry_;
  HURange range_;
  std::unique_ptr<std::int16_t[], Free> voxels_;
};

struct BlockBounds;

class LAOReference {
public:
  // The volume must outlive this object. Throws lao::Error for invalid parameters or volumes < 2 voxels wide.
  LAOReference(const Volume& ct, const VolumeProperty& vp, const LAOParameters& p);
  ~LAOReference();
  LAOReference(LAOReference&&) noexcept;

  int directionCount() const { return static_cast<int>(setup_.dirs.size()); }
  int directionsDone() const { return done_; }
  const LAOSetup& setup() const { return setup_; }
  const std::vector<glm::dvec3>& directions() const { return setup_.dirs; }
  const std::vector<double>& weights() const { return setup_.weights; }
  int samplesPerRay() const { return setup_.samplesPerRay(); } // M + 1
  double step() const { return setup_.step; }                  // Delta, mm

  // Lights only the voxels of the index box [lo, hi] (inclusive); the others keep light 1. A distributed
  // piece's own voxels: its halo is read by their rays, not lit. Before the first direction (lao::Error
  // after).
  void lightOnly(const glm::ivec3& lo, const glm::ivec3& hi);
  // Eq. 9: adds the next n directions (A^k = (1/k) w_k A_k + (1 - 1/k) A^{k-1}). Returns false when
  // cancelled, leaving the result at the previous count.
  bool addDirections(int n, const LAOComputeOptions& opt = {});
  bool computeAll(const LAOComputeOptions& opt = {}) { return addDirections(directionCount() - done_, opt); }
  const LightVolume& result() const;
  // The light moved out, for a caller that is done with the pass (no further directions or re-lights): the
  // light of a large volume is not held twice.
  LightVolume takeResult();
  double raySamples() const { return samplesTaken_; }       // samples evaluated so far (statistics)
  std::size_t tracedPoints() const { return activeCount_; } // voxels (or points) the pass traces

  // ---- re-lighting a region (LightRegion.h; reference mode) ----
  // Whether (vp, p) can replace this pass's state by a region update: the same rays and sampling, so only
  // the tables and clip planes differ, and the same kernel (emission on or off); `why` says what differs.
  bool canRelight(const VolumeProperty& vp, const LAOParameters& p, const char** why) const;
  // Takes the new state. The voxels whose light can differ (merged with a region still queued) restart at
  // zero directions (light 1) and are queued for relightStep(); returns the points queued (active voxels of
  // the region). Before any direction it only takes the state.
  std::size_t beginRelight(const VolumeProperty& vp, const LAOParameters& p);
  // Replays up to `chunks` of the direction steps taken so far (the same steps, so the result is a full
  // pass's bit for bit) on the queued points; false when cancelled (the steps replayed so far stay).
  bool relightStep(int chunks, const LAOComputeOptions& opt = {});
  int relightPending() const; // steps left to replay (0: nothing queued)
  std::size_t relightPoints() const { return relightCount_; }
  std::size_t relightRegionVoxels() const { return relightVoxels_; }
  long lightVersion() const { return lightVersion_; } // moves with every change of the light
  // Point mode: the positions of the points (run order), and a pass of another plan over the same points
  // taken over: their light, its direction steps, and the points flagged in `queued` re-lit (relightStep).
  std::vector<glm::vec3> pointPositions() const;
  // Point mode: 1 for a removed point lit from its projection onto the cut (its position above).
  const std::vector<std::uint8_t>& pointsProjected() const { return projected_; }
  std::size_t resume(std::vector<glm::vec3> light, std::vector<std::pair<int, int>> history,
                     std::vector<std::uint8_t> queued);
  const std::vector<std::pair<int, int>>& history() const { return history_; }

  // A_k(x) of Eq. 6 (with Eq. 8's emission) for one voxel and direction, unweighted.
  glm::vec3 directionalLight(const glm::ivec3& voxel, int direction) const;
  // Eq. 7 at one voxel over all directions, independent of the progressive state.
  glm::vec3 incidentLight(const glm::ivec3& voxel) const;

private:
  explicit LAOReference(LAOSetup setup);
  // One ray direction in index space, sampled M + 1 times from t = a to t = R.
  struct Ray {
    glm::vec3 firstOffset; // index-space offset of the first sample (t = a) from the voxel
    glm::vec3 step;        // index-space step Delta
    float lInner;          // l_i = s_i / (R - a) of the interior samples (Sec. 4.2); the end samples get half
  };
  Ray rayFor(int direction) const;
  glm::vec3 trace(const Ray& ray, const glm::vec3& start, long* samples) const;
  template <bool Emission> glm::vec3 trace(const Ray& ray, const glm::vec3& start, long* samples) const;
  int insideCount(const Ray& ray, const glm::vec3& q) const;
  void insideCounts(const Ray& ray, const glm::vec3& q0, int stride, int first, int end, int* out) const;

public:
  // Points start + (i * stride, 0, 0), i < count, in voxel index coordinates (stride: whole voxels), so the
  // row pass shares their trilinear weights. offset: their place in the compact result.
  struct Run {
    glm::vec3 start;
    int count;
    int stride;
    std::size_t offset;
    std::size_t target = 0; // light-volume index (voxel mode) or point index (point mode) of the first point
    int first = 0;          // the points are start + ((first + i) * stride, 0, 0): a part of a longer run
  };
  // LAO at the given points only, on `field` (e.g. the packed volume reconstructed on the CT grid where
  // the rays read it; its grid and range must be the setup's): the multiresolution fast path. Points
  // removed by the clip planes take the light of their projection onto the kept region (projectToKept),
  // so the light is continuous across a cut face. Results in pointLight(), in run order.
  LAOReference(PaddedField field, const LAOSetup& setup, std::vector<Run> points);
  const std::vector<glm::vec3>& pointLight() const { return pointLight_; }

public:
  struct RowScratch; // the row kernel's per-thread buffers (LAOReferenceRows.cxx)

private:
  void buildActive(bool skipEmpty);
  void takeState(LAOSetup setup, const VolumeProperty& vp);
  void queueRegion();  // relightRuns_ from runs_ and relightRegion_, the region's light reset to 1
  glm::vec3* output(); // the light per voxel (reference mode) or per point: what a run's target indexes
  void traceRun(const Run& run, const Ray* rays, const float* weights, int nRays, glm::vec3* out,
                long* samples) const;
  template <bool Emission, int Stride>
  void traceRunImpl(const Run& run, const Ray* rays, const float* weights, int nRays, glm::vec3* out,
                    long* samples, RowScratch& s) const;

  const Volume* ct_ = nullptr;           // reference mode: the input (for the visibility mask)
  LAOSetup setup_;                       // grid, M, Delta, directions, tables (halfT, c_E) and clip planes
  std::vector<float> emissionPlanar_[3]; // setup_.emission per channel (the row kernel)
  PaddedField padded_;                   // the field every sample reads
  std::vector<Run> runs_;                // the voxels the pass computes (visible and not clipped)
  std::size_t activeCount_ = 0;
  int activeFor_ = -1; // skipEmpty value runs_ were built for
  VolumeProperty vp_;  // reference mode: for the visibility mask
  int done_ = 0;
  mutable LightVolume light_; // made by result() when first needed
  bool pointMode_ = false;
  std::vector<glm::vec3> pointLight_;
  std::vector<std::uint8_t> projected_; // point mode: per point, lit from its projection onto the cut
  std::vector<glm::vec3> scratch_;      // the directions of one addDirections call, per active point
  double samplesTaken_ = 0.0;
  // Region updates: the direction steps taken (k0, n), which a re-light replays; the visibility mask the
  // runs were built from; the queued region, its runs and the next step to replay (-1: none queued).
  std::vector<std::pair<int, int>> history_;
  std::vector<std::uint8_t> visible_;
  std::unique_ptr<BlockBounds> bounds_;
  std::vector<std::uint8_t> relightRegion_;
  std::vector<Run> relightRuns_;
  std::vector<glm::vec3> relightScratch_;
  std::size_t relightCount_ = 0, relightVoxels_ = 0;
  int relightNext_ = -1;
  long lightVersion_ = 0;
  glm::ivec3 litLo_{0}, litHi_{std::numeric_limits<int>::max() - 1}; // lightOnly()
};

} // namespace lao
