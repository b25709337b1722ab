#pragma once
// The one interface lao::Pipeline drives an LAO pass and its renderer through (docs/ARCHITECTURE.md, "Passes
// and the factory"): one implementation per engine x resolution (CPU or GL, full resolution or the packed
// multiresolution layout), all made by the factory (PassFactory.h), which alone tests the engine and the LOD
// mode and owns the GL fallbacks with their reasons. Private to the pipeline library.
#include "LAOCore/Camera.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/RGBImage.h"
#include "LAOCore/Renderer.h"
#include "LAOCore/Volume.h"
#include "LAOCore/VolumeProperty.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace lao {

class LAOPass {
public:
  virtual ~LAOPass() = default;
  virtual int directionCount() const = 0; // K
  virtual int directionsDone() const = 0; // k
  // Eq. 9 over the next n directions; false when cancelled (the light stays at its last full step).
  virtual bool addDirections(int n, const LAOComputeOptions& o) = 0;
  // Moves whenever the light changes (a direction step or a region update): caches key on it.
  virtual long lightVersion() const { return directionsDone(); }
  virtual LightVolume lightOnGrid() = 0;
  // Slices [z0, z1) of the light on the CT grid, where the pass can make them without the whole grid;
  // false: the caller copies them from lightOnGrid().
  virtual bool lightSlices(int, int, glm::vec3*) { return false; }
  virtual double raySamples() const = 0;
  virtual std::size_t pointsTraced() const = 0;
  virtual std::size_t lightBytes() const { return 0; }
  virtual bool tracesAllVoxels() const = 0;
  // How the pass traces, when it is not its usual way (the CPU packed pass without its field), in words.
  virtual std::string method() const { return {}; }
  // The renderer of this engine and resolution over this pass's light.
  virtual std::unique_ptr<class FrameRenderer> makeRenderer() = 0;

  // ---- region updates (Pipeline.h, "Re-lighting a region") ----
  // Whether this pass re-lights regions at all (then canRelight() still checks each change).
  virtual bool relightsRegions() const { return false; }
  // Whether beginRelight() can take the state (vp, p) in place of the pass's own: same grid, rays and
  // sampling, only TFs or clip planes changed. False: the pipeline restarts the pass (and says why).
  virtual bool canRelight(const VolumeProperty&, const LAOParameters&, const char** why) const {
    *why = "this engine and resolution re-light only by a full pass";
    return false;
  }
  // Takes the new state and queues the points whose light can differ (merged with a region still being
  // re-lit); their light shows as at zero directions until relightStep() brings them to k. Returns the
  // points queued.
  virtual std::size_t beginRelight(const VolumeProperty&, const LAOParameters&) { return 0; }
  // Re-traces the queued points through up to `chunks` of the direction steps taken so far (the same
  // steps, so the result is the full pass's bit for bit); false when cancelled. relightPending(): steps
  // left for the queued points (0: none queued).
  virtual bool relightStep(int /*chunks*/, const LAOComputeOptions&) { return true; }
  virtual int relightPending() const { return 0; }
  virtual std::size_t relightPoints() const { return 0; } // points in the region being re-lit
};

// A frame of the project's own ray caster over a pass's light (the pass of the same engine and resolution,
// which must outlive it).
class FrameRenderer {
public:
  virtual ~FrameRenderer() = default;
  // needLight: the shading reads the LAO light. cacheRoom: bytes the renderer's caches may take.
  virtual RGBImage render(const Camera& camera, const RenderSettings& settings, bool needLight,
                          std::size_t cacheRoom, RenderStats* stats) = 0;
  virtual std::size_t cacheBytes() const { return 0; }
};

} // namespace lao
