#include "LAOPipeline/Pipeline.h"

#include "LAOCore/Classification.h"
#include "LAOCore/DisplayVolume.h"
#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"
#include "LAOPipeline/PassFactory.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace lao {

struct Pipeline::State {
  std::shared_ptr<const Volume> ct;
  std::shared_ptr<const VolumeSource> source; // instead of ct: read slab by slab (auto LOD)
  HURange range;
  VolumeProperty vp;
  LAOParameters lao;
  LODOptions lod;
  Engine engine = Engine::Auto;
  unsigned threads = 0;
  bool traceAll = false; // CPU full LOD: trace the voxels no visible cell reads too
  bool releaseData = false;
  std::size_t memoryLimit = std::numeric_limits<std::size_t>::max();
  std::function<void(double)> progress;
};

namespace {
// Every step-th voxel's light, a CT slice at a time where the pass reconstructs slices (auto LOD), else
// from its light on the whole grid.
LightVolume lightOnDisplayGrid(LAOPass& pass, const Geometry& ct, int step) {
  LightVolume out(displayGrid(ct, step));
  const glm::ivec3 d = out.dims();
  std::vector<glm::vec3> slice(static_cast<std::size_t>(ct.dims.x) * ct.dims.y);
  std::unique_ptr<LightVolume> whole;
  for (int k = 0; k < d.z; ++k) {
    const int z = k * step;
    if (!whole && !pass.lightSlices(z, z + 1, slice.data()))
      whole = std::make_unique<LightVolume>(pass.lightOnGrid());
    const glm::vec3* in = whole ? &whole->voxels[static_cast<std::size_t>(z) * slice.size()] : slice.data();
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i)
        out.at(i, j, k) = in[static_cast<std::size_t>(j * step) * ct.dims.x + i * step];
  }
  return out;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Light LOD exists in the CPU packed pass only; forcing GL with it is refused rather than ignored.
void checkCombination(Engine engine, const LODOptions& lod) {
  if (lod.light.on() && lod.mode != LODMode::Auto)
    throw Error("light LOD needs auto LOD (--lod auto): it interpolates light inside packed 16^3 blocks");
  if (lod.light.on() && engine == Engine::GL)
    throw Error("light LOD runs on the CPU engine only: use engine cpu or auto, or switch light LOD off");
}
} // namespace

// The worker's side: what was last applied, and everything built from it: the engine's resources (data and
// LOD levels) and the LAO pass with its renderer (LAO level), all made by the factory (PassFactory.h).
struct Pipeline::Work {
  State state;
  std::uint64_t generation = 0;
  EngineResources res;
  std::unique_ptr<LAOPass> pass; // exactly one, of the resolved engine and the LOD mode
  std::unique_ptr<FrameRenderer> renderer;
  LightSnapshot snapshot;
  long snapshotVersion = -1;
  int snapshotStep = 1;
  std::string regionRestartReason;
  bool relightBegan = false; // the last sync() began a region update: the step returns at once

  ~Work() {
    res.makeCurrent();
    resetLAO();
  }
  void resetLAO() {
    renderer.reset();
    pass.reset();
    snapshot = {};
    snapshotVersion = -1;
  }
  // The CT grid the light lies on.
  Geometry geometry() const {
    if (state.ct) return state.ct->geometry;
    if (state.source) return state.source->geometry();
    if (res.pyramid) return res.pyramid->geometry();
    throw Error("the pipeline has no volume");
  }
  int directionCount() const { return pass ? pass->directionCount() : 0; }
  int directionsDone() const { return pass ? pass->directionsDone() : 0; }
  PassInputs inputs() const {
    PassInputs in;
    in.ct = state.ct.get();
    in.source = state.source;
    in.vp = state.vp;
    in.lao = state.lao;
    in.lod = state.lod;
    in.asked = state.engine;
    in.traceAll = state.traceAll;
    in.memoryLimit = state.memoryLimit;
    return in;
  }
};

Pipeline::Pipeline() : wanted_(std::make_unique<State>()), work_(std::make_unique<Work>()) {}
Pipeline::~Pipeline() = default;

void Pipeline::markDirty(unsigned level) {
  dirty_ |= level;
  ++generation_;
  cancel_ = true; // a running step stops at its next chunk; the next step applies the change
}

void Pipeline::setVolume(std::shared_ptr<const Volume> ct) {
  if (!ct) throw Error("setVolume: no volume");
  ct->geometry.validate("volume");
  const HURange range = scalarRange(*ct);
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->ct = std::move(ct);
  wanted_->source.reset();
  wanted_->range = range;
  markDirty(kDirtyData);
}

void Pipeline::setVolumeSource(std::shared_ptr<const VolumeSource> source) {
  if (!source) throw Error("setVolumeSource: no source");
  source->geometry().validate(source->describe().c_str());
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->ct.reset();
  wanted_->source = std::move(source);
  wanted_->range = {}; // the pyramid's block ranges give it, once built
  markDirty(kDirtyData);
}

void Pipeline::setVolumeProperty(const VolumeProperty& vp) {
  vp.validate();
  std::lock_guard<std::mutex> lock(mutex_);
  if (vp == wanted_->vp) return;
  wanted_->vp = vp;
  // The LOD selection reads it.
  markDirty(wanted_->lod.mode == LODMode::Auto ? kDirtyLOD | kDirtyRegionLOD : kDirtyRegion);
}

// Every setting change goes through here: the field table says what each changed row invalidates
// (ParameterField::invalidates); the LAO rows that are TFs also reselect the LOD when they change what is
// significant (LODSelection's significance table). Rendering rows invalidate nothing here (the next
// render() takes them); the data level (slice subdivision) is the front end's, which sets a new volume.
void Pipeline::setSettings(const Settings& s) {
  s.validate(); // ranges, then the rules across rows (light LOD needs auto LOD and the CPU engine)
  const LODOptions lod = s.lod();
  lod.settings.validate();
  std::lock_guard<std::mutex> lock(mutex_);
  State& w = *wanted_;
  Settings now = s;
  now.lao = w.lao;
  now.setLOD(w.lod);
  now.engine = w.engine;
  unsigned level = 0;
  for (const ParameterField& f : parameterFields()) {
    if (fieldEquals(f, s, now)) continue;
    switch (f.invalidates) {
    case Invalidation::Region:
      level |= kDirtyRegion;
      break;
    case Invalidation::LAO:
      level |= kDirtyLAO;
      break;
    case Invalidation::LOD:
      level |= kDirtyLOD;
      break;
    case Invalidation::Engine:
      level |= kDirtyEngine;
      break;
    default:
      break;
    }
  }
  if ((level & (kDirtyLAO | kDirtyRegion)) && w.lod.mode == LODMode::Auto && w.ct &&
      (!(s.lao.absorption == w.lao.absorption) || !(s.lao.emission == w.lao.emission)) &&
      significanceTable(w.vp, s.lao, w.range.lo, w.range.hi) !=
          significanceTable(w.vp, w.lao, w.range.lo, w.range.hi))
    level |= kDirtyLOD | kDirtyRegionLOD;
  if (!level) return;
  w.lao = s.lao;
  w.lod = lod;
  w.engine = s.engine;
  markDirty(level);
}

Settings Pipeline::settings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  Settings s;
  s.lao = wanted_->lao;
  s.setLOD(wanted_->lod);
  s.engine = wanted_->engine;
  return s;
}

void Pipeline::setParameters(const LAOParameters& p) {
  p.validate();
  Settings s = settings();
  s.lao = p;
  setSettings(s);
}

void Pipeline::setLOD(const LODOptions& lod) {
  lod.settings.validate();
  Settings s = settings();
  checkCombination(s.engine, lod);
  s.setLOD(lod);
  setSettings(s);
}

void Pipeline::setEngine(Engine e) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    checkCombination(e, wanted_->lod);
    if (e == wanted_->engine) { // set again while its set-up is pending (a forced GL that failed): retried
      if (dirty_ & kDirtyEngine) markDirty(kDirtyEngine);
      return;
    }
  }
  Settings s = settings();
  s.engine = e;
  setSettings(s);
}

void Pipeline::setThreads(unsigned threads) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->threads = threads; // no invalidation: the result does not depend on it
  work_->state.threads = threads;
}

void Pipeline::setTraceAllVoxels(bool all) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (wanted_->traceAll == all) return;
  wanted_->traceAll = all;
  markDirty(kDirtyLAO);
}

bool Pipeline::tracesAllVoxels() const {
  return work_->pass && work_->pass->tracesAllVoxels();
}

void Pipeline::setReleaseDataFlag(bool release) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->releaseData = release; // no invalidation: it changes what is kept, not what is computed
  work_->state.releaseData = release;
}

void Pipeline::setMemoryLimit(std::size_t bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->memoryLimit = bytes; // takes effect at the next renderer (LAO restart)
}

void Pipeline::setProgressCallback(std::function<void(double)> f) {
  std::lock_guard<std::mutex> lock(mutex_);
  wanted_->progress = f;
  work_->state.progress = std::move(f);
}

void Pipeline::cancel() {
  cancel_ = true;
}

std::uint64_t Pipeline::generation() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return generation_;
}

PipelineCounters Pipeline::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::shared_ptr<const Volume> Pipeline::volume() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->ct;
}
HURange Pipeline::range() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->range;
}
VolumeProperty Pipeline::volumeProperty() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->vp;
}
LAOParameters Pipeline::parameters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->lao;
}
LODOptions Pipeline::lod() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->lod;
}

void Pipeline::sync() {
  unsigned taken = 0;
  try {
    apply(&taken);
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_); // nothing half-applied is taken for done
    dirty_ |= taken;
    throw;
  }
}

void Pipeline::apply(unsigned* taken) {
  unsigned d;
  State s;
  std::uint64_t gen;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    d = dirty_;
    if (!d) return;
    s = *wanted_;
    *taken = d;
    dirty_ = 0;
    gen = generation_;
    cancel_ = false;
  }
  Work& w = *work_;
  if (d == kDirtyRegion && relight(s)) {
    w.generation = gen;
    w.relightBegan = true;
    return;
  }
  if ((d & kDirtyRegionLOD) && !(d & ~(kDirtyRegion | kDirtyLOD | kDirtyRegionLOD)) && w.pass) {
    std::lock_guard<std::mutex> lock(mutex_); // a TF edit a region update could take, but for the LOD
    ++counters_.regionRestarts;
    w.regionRestartReason = "the TF edit changes what the auto LOD selection reads: the volume is packed "
                            "again (re-packing only the blocks whose level changes is not done)";
  }
  const bool released = !s.ct && w.res.pyramid && w.res.pyramid->released() && !(d & kDirtyData);
  if (!s.ct && !s.source && !released) throw Error("the pipeline has no volume: load one first");
  if (s.source && s.lod.mode != LODMode::Auto)
    throw Error(cat(s.source->describe(),
                    " is read slab by slab, which needs auto LOD (--lod auto): full LOD "
                    "holds the whole volume"));
  if (released && (d & (kDirtyLOD | kDirtyEngine)))
    throw Error("the pipeline released the CT after packing (release-data flag): set the volume again before "
                "changing the TF, the LOD or the engine");
  w.res.makeCurrent();
  auto count = [&](long PipelineCounters::*c) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(counters_.*c);
  };
  if (d & (kDirtyData | kDirtyEngine | kDirtyLOD)) w.resetLAO(); // passes read the textures below
  if (d & (kDirtyData | kDirtyEngine)) {
    w.res.dropTextures();
    if (d & kDirtyEngine) resolveEngine(s.engine, s.lod, w.res);
    w.res.pyramid.reset();
    if (d & kDirtyData) count(&PipelineCounters::volumes);
    d |= kDirtyLOD;
  }
  w.state = s;
  if (d & kDirtyLOD) {
    if (buildResolution(w.inputs(), w.res)) count(&PipelineCounters::lodSelections);
    if (s.source && w.res.pyramid) streamedRange(s);
    if (w.res.packed && s.releaseData) releaseData(s);
  }
  uploadForEngine(w.inputs(), w.res);
  w.resetLAO(); // the pass is built when step(), render() or light() needs it (ensurePass)
  relightsRegions_ = false;
  w.generation = gen;
}

bool Pipeline::relight(const State& s) {
  Work& w = *work_;
  const char* why = "";
  if (!w.pass) return false; // nothing lit yet: the new pass starts from the new state anyway
  w.res.makeCurrent();
  if (!w.pass->canRelight(s.vp, s.lao, &why)) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.regionRestarts;
    w.regionRestartReason = why;
    return false;
  }
  w.state = s;
  const std::size_t points = w.pass->beginRelight(s.vp, s.lao);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.regionUpdates;
  counters_.regionPoints += static_cast<long>(points);
  return true;
}

// A streamed volume's HU range: its blocks' (the pyramid holds no voxel outside them).
void Pipeline::streamedRange(const State& s) {
  const HURange r = scalarRange(*work_->res.pyramid);
  work_->state.range = r;
  std::lock_guard<std::mutex> lock(mutex_);
  if (wanted_->source == s.source) wanted_->range = r;
}

// The release-data flag, right after packing: the packed volume needs neither the CT nor the pyramid's data.
void Pipeline::releaseData(State& s) {
  Work& w = *work_;
  w.res.pyramid->releaseData();
  std::lock_guard<std::mutex> lock(mutex_);
  if (wanted_->ct == s.ct) wanted_->ct.reset(); // unless a new volume is already waiting
  w.state.ct.reset();
  s.ct.reset();
}

void Pipeline::ensurePass() {
  Work& w = *work_;
  if (w.pass) return;
  w.pass = makePass(w.inputs(), w.res);
  relightsRegions_ = w.pass->relightsRegions();
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.laoRestarts;
}

PipelineProgress Pipeline::step(double seconds, int maxDirections) {
  sync();
  ensurePass();
  Work& w = *work_;
  w.res.makeCurrent();
  PipelineProgress out;
  out.total = w.directionCount();
  const int target = maxDirections > 0 ? std::min(maxDirections, out.total) : out.total;
  const int start = w.directionsDone();
  const auto t0 = std::chrono::steady_clock::now();
  int chunk = 1; // the first direction alone: it measures the cost of one
  LAOComputeOptions o;
  o.threads = w.state.threads;
  o.cancel = &cancel_;
  // A queued region update first: its points replay the steps taken so far, one step at a time.
  const bool began = std::exchange(w.relightBegan, false); // then the reset light is published first
  while (!began && w.pass->relightPending() > 0 && !cancel_) {
    if (!w.pass->relightStep(1, o)) break;
    if (secondsSince(t0) >= seconds) break;
  }
  while (w.pass->relightPending() == 0 && w.directionsDone() < target) { // (nothing left to re-light)
    const int before = w.directionsDone(), n = std::min(chunk, target - before);
    if (w.state.progress)
      o.progress = [&, before, n](double f) {
        w.state.progress((before - start + f * n) / std::max(1, target - start));
      };
    const auto tk = std::chrono::steady_clock::now();
    if (!w.pass->addDirections(n, o)) {
      out.cancelled = true;
      break;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      counters_.directions += n;
    }
    const double elapsed = secondsSince(t0);
    if (elapsed >= seconds) break;
    // As many as fit, in double first: computeAll's 1e30 s would overflow an int (one direction a chunk).
    const double fit = (seconds - elapsed) / std::max(secondsSince(tk) / n, 1e-9);
    chunk =
        static_cast<int>(std::clamp(fit, 1.0, static_cast<double>(std::max(1, target - w.directionsDone()))));
  }
  out.done = w.directionsDone();
  out.relightLeft = w.pass->relightPending();
  if (out.relightLeft > 0)
    out.relighting =
        static_cast<double>(w.pass->relightPoints()) / std::max<std::size_t>(1, w.pass->pointsTraced());
  std::lock_guard<std::mutex> lock(mutex_);
  out.cancelled = out.cancelled || generation_ != w.generation || (out.relightLeft > 0 && cancel_);
  return out;
}

LightSnapshot Pipeline::light() {
  Work& w = *work_;
  {
    // The guard: light computed for a state that has changed since is never handed out.
    std::lock_guard<std::mutex> lock(mutex_);
    if (generation_ != w.generation || w.generation == 0) return {};
  }
  ensurePass();
  const int step = lightStep_.load();
  if (w.snapshot.light && w.snapshotVersion == w.pass->lightVersion() && w.snapshotStep == step)
    return w.snapshot;
  w.res.makeCurrent();
  w.snapshot.light = std::make_shared<const LightVolume>(
      step == 1 ? w.pass->lightOnGrid() : lightOnDisplayGrid(*w.pass, w.geometry(), step));
  w.snapshotVersion = w.pass->lightVersion();
  w.snapshotStep = step;
  w.snapshot.done = w.directionsDone();
  w.snapshot.total = w.directionCount();
  w.snapshot.generation = w.generation;
  return w.snapshot;
}

void Pipeline::setLightStep(int step) {
  displayGrid(Geometry{}, step); // validates it
  lightStep_ = step;
}

bool Pipeline::lightSlices(int z0, int z1, glm::vec3* out) {
  Work& w = *work_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (generation_ != w.generation || w.generation == 0) return false;
  }
  ensurePass();
  w.res.makeCurrent();
  if (!w.pass->lightSlices(z0, z1, out)) {
    const LightSnapshot s = light(); // the full grid exists already (or its GL download)
    const glm::ivec3 d = s.light->dims();
    if (z0 < 0 || z1 > d.z || z0 >= z1)
      throw Error(cat("lightSlices: slices [", z0, ", ", z1, ") of a grid of ", d.z));
    const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
    std::copy(s.light->voxels.begin() + plane * z0, s.light->voxels.begin() + plane * z1, out);
  }
  return true;
}

RGBImage Pipeline::render(const Camera& camera, const RenderSettings& settings, RenderStats* stats) {
  sync();
  ensurePass();
  Work& w = *work_;
  w.res.makeCurrent();
  RenderSettings rs = settings;
  if (!rs.threads) rs.threads = w.state.threads;
  rs.validate();
  const bool needLight = rs.shading == Shading::LAO || rs.shading == Shading::LAOPhong;
  if (!w.renderer) w.renderer = w.pass->makeRenderer();
  // The caches may take what the memory limit leaves beside everything else the pipeline holds.
  const std::size_t held = bytesHeld() - w.renderer->cacheBytes(), limit = wantedMemoryLimit();
  RGBImage img = w.renderer->render(camera, rs, needLight, limit > held ? limit - held : 0, stats);
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.renders;
  return img;
}

void Pipeline::prepare() {
  sync();
  // On GL the pass is built (its shaders compiled) here, so a GL failure settles the engine now.
  if (buildsPassToPrepare(work_->res)) ensurePass();
}

int Pipeline::directionCount() {
  sync();
  ensurePass();
  return work_->directionCount();
}

Engine Pipeline::engine() const {
  return work_->res.resolved;
}
const std::string& Pipeline::engineReason() const {
  return work_->res.reason;
}
std::string Pipeline::renderer() const {
  return work_->res.context ? work_->res.context->info().renderer : std::string("CPU");
}
const LODSelection* Pipeline::lodSelection() const {
  return work_->res.selection.get();
}

std::string Pipeline::passMethod() const {
  return work_->pass ? work_->pass->method() : std::string();
}

const std::string& Pipeline::regionRestartReason() const {
  return work_->regionRestartReason;
}

double Pipeline::raySamples() const {
  return work_->pass ? work_->pass->raySamples() : 0.0;
}

std::size_t Pipeline::wantedMemoryLimit() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->memoryLimit;
}

std::size_t Pipeline::bytesHeld() const {
  const Work& w = *work_;
  std::size_t n = w.state.ct ? w.state.ct->voxels.size() * sizeof(std::int16_t) : 0;
  if (w.res.pyramid) n += w.res.pyramid->bytes();
  if (w.res.packed) n += w.res.packed->bytes();
  if (w.pass) n += w.pass->lightBytes();
  if (w.renderer) n += w.renderer->cacheBytes();
  return n;
}

std::size_t Pipeline::pointsTraced() const {
  const Work& w = *work_;
  if (w.pass) return w.pass->pointsTraced();
  if (w.res.packed)
    return static_cast<std::size_t>(w.res.packed->atlasSize().x) * w.res.packed->atlasSize().y *
           w.res.packed->atlasSize().z;
  return w.state.ct ? w.state.ct->geometry.voxelCount() : 0;
}

} // namespace lao
