#include "LAOPipeline/Pipeline.h"

#include "LAOCore/BlockPyramid.h"
#include "LAOCore/Classification.h"
#include "LAOCore/Error.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/ParameterTable.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLLAOPass.h"
#include "LAOGL/GLPackedLAOPass.h"
#include "LAOGL/GLRenderPass.h"
#include "LAOGL/GLVolumeTextures.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <limits>

namespace lao {

struct Pipeline::State {
  std::shared_ptr<const Volume> ct;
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
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool softwareRenderer(const std::string& renderer) {
  for (const char* sw : {"llvmpipe", "softpipe", "SwiftShader", "swrast"})
    if (renderer.find(sw) != std::string::npos) return true;
  return false;
}

// Light LOD exists in the CPU packed pass only; forcing GL with it is refused rather than ignored.
void checkCombination(Engine engine, const LODOptions& lod) {
  if (lod.light.on() && lod.mode != LODMode::Auto)
    throw Error("light LOD needs auto LOD (--lod auto): it interpolates light inside packed 16^3 blocks");
  if (lod.light.on() && engine == Engine::GL)
    throw Error("light LOD runs on the CPU engine only: use engine cpu or auto, or switch light LOD off");
}
} // namespace

// The worker's side: what was last applied, and everything built from it. GL objects are declared after
// the context so they are released first.
struct Pipeline::Work {
  State state;
  std::uint64_t generation = 0;
  Engine resolved = Engine::CPU;
  std::string reason = "not started";
  std::unique_ptr<gl::HeadlessContext> context;
  // data level
  std::unique_ptr<BlockPyramid> pyramid;
  std::unique_ptr<gl::GLVolumeTexture> glVolume;
  // LOD level
  std::unique_ptr<LODSelection> selection;
  std::unique_ptr<PackedVolume> packed;
  std::unique_ptr<gl::GLPackedTextures> glPacked;
  // LAO level: exactly one pass, by engine and LOD
  std::unique_ptr<LAOReference> cpuFull;
  std::unique_ptr<PackedLAO> cpuPacked;
  std::unique_ptr<gl::GLLAOPass> glFull;
  std::unique_ptr<gl::GLPackedLAOPass> glPackedLAO;
  // render caches, valid for the current LAO pass
  std::unique_ptr<PackedRenderer> packedRenderer;
  int packedRendererDone = -1;
  long packedFrames = 0;                                    // frames of the current pass's packed renderer
  std::vector<glm::vec3> downloadedAtlas, downloadedBlocks; // GL packed light, for lightSlices()
  int downloadedDone = -1;
  std::unique_ptr<gl::GLRenderPass> glRender;
  LightSnapshot snapshot;

  ~Work() {
    if (context) context->makeCurrent();
    resetLAO();
    glPacked.reset();
    glVolume.reset();
  }
  bool autoLOD() const { return state.lod.mode == LODMode::Auto; }
  void resetLAO() {
    glRender.reset();
    packedRenderer.reset();
    packedRendererDone = -1;
    packedFrames = 0;
    downloadedDone = -1;
    std::vector<glm::vec3>().swap(downloadedAtlas);
    std::vector<glm::vec3>().swap(downloadedBlocks);
    cpuFull.reset();
    cpuPacked.reset();
    glFull.reset();
    glPackedLAO.reset();
    snapshot = {};
  }
  int directionCount() const {
    return cpuFull       ? cpuFull->directionCount()
           : cpuPacked   ? cpuPacked->directionCount()
           : glFull      ? glFull->directionCount()
           : glPackedLAO ? glPackedLAO->directionCount()
                         : 0;
  }
  int directionsDone() const {
    return cpuFull       ? cpuFull->directionsDone()
           : cpuPacked   ? cpuPacked->directionsDone()
           : glFull      ? glFull->directionsDone()
           : glPackedLAO ? glPackedLAO->directionsDone()
                         : 0;
  }
  // GL dispatches one direction at a time, so a cancel is seen between directions.
  template <typename Pass> static bool glDirections(Pass& pass, int n, const LAOComputeOptions& o) {
    for (int i = 0; i < n; ++i) {
      if (o.cancel && o.cancel->load()) return false;
      pass.addDirections(1);
      glFinish(); // the timing of step() needs the work done, not queued
      if (o.progress) o.progress(static_cast<double>(i + 1) / n);
    }
    return true;
  }
  bool addDirections(int n, const LAOComputeOptions& o) {
    if (cpuFull) return cpuFull->addDirections(n, o);
    if (cpuPacked) return cpuPacked->addDirections(n, o);
    if (glFull) return glDirections(*glFull, n, o);
    return glDirections(*glPackedLAO, n, o);
  }
  LightVolume lightOnGrid() const {
    if (cpuFull) return cpuFull->result();
    if (cpuPacked) return cpuPacked->toLightVolume();
    if (glFull) return glFull->download();
    std::vector<glm::vec3> atlas, blocks;
    glPackedLAO->download(&atlas, &blocks);
    return packed->reconstructField(atlas, blocks);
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
  wanted_->range = range;
  markDirty(kDirtyData);
}

void Pipeline::setVolumeProperty(const VolumeProperty& vp) {
  vp.validate();
  std::lock_guard<std::mutex> lock(mutex_);
  if (vp == wanted_->vp) return;
  wanted_->vp = vp;
  markDirty(kDirtyLOD);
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
  if ((level & kDirtyLAO) && w.lod.mode == LODMode::Auto && w.ct &&
      (!(s.lao.absorption == w.lao.absorption) || !(s.lao.emission == w.lao.emission)) &&
      significanceTable(w.vp, s.lao, w.range.lo, w.range.hi) !=
          significanceTable(w.vp, w.lao, w.range.lo, w.range.hi))
    level |= kDirtyLOD;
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
  // GL's full-resolution pass lights every voxel; the CPU one skips the unread ones unless asked; the
  // packed passes light what the renderer can read.
  const Work& w = *work_;
  return !w.autoLOD() && (w.resolved == Engine::GL || w.state.traceAll);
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

namespace {
// auto: GL unless it is missing, software rendering, or the light LOD (CPU only) is on.
void resolveEngine(Engine asked, const LODOptions& lod, Engine* resolved, std::string* reason,
                   std::unique_ptr<gl::HeadlessContext>* context) {
  context->reset();
  *resolved = Engine::CPU;
  if (asked == Engine::CPU) {
    *reason = "the CPU engine, as chosen";
    return;
  }
  if (asked == Engine::Auto && lod.light.on()) {
    *reason = "the CPU engine: light LOD runs on the CPU only";
    return;
  }
  try {
    *context = gl::HeadlessContext::create();
  } catch (const Error& e) {
    if (asked == Engine::GL) throw EnvironmentError(e.what()); // forced GL the machine lacks: exit 2
    *reason = cat("the CPU engine: GL unavailable (", e.what(), ")");
    return;
  }
  const gl::GLInfo info = (*context)->info(); // a copy: the context may be released below
  if (asked == Engine::Auto && softwareRenderer(info.renderer) && !gl::softwareGLAsGPU()) {
    context->reset();
    *reason = cat("the CPU engine: OpenGL is software rendering (", info.renderer,
                  "), where the CPU engine is faster; engine gl forces GL");
    return;
  }
  *resolved = Engine::GL;
  *reason = cat("GL: OpenGL ", info.version, " on ", info.renderer, " (", info.platform, ")");
}
} // namespace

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
  const bool released = !s.ct && w.pyramid && w.pyramid->released() && !(d & kDirtyData);
  if (!s.ct && !released) throw Error("the pipeline has no volume: load one first");
  if (released && (d & (kDirtyLOD | kDirtyEngine)))
    throw Error("the pipeline released the CT after packing (release-data flag): set the volume again before "
                "changing the TF, the LOD or the engine");
  if (w.context) w.context->makeCurrent();
  auto count = [&](long PipelineCounters::*c) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++(counters_.*c);
  };
  if (d & (kDirtyData | kDirtyEngine | kDirtyLOD)) w.resetLAO(); // passes read the textures below
  if (d & (kDirtyData | kDirtyEngine)) {
    w.glPacked.reset();
    w.packed.reset();
    w.glVolume.reset();
    if (d & kDirtyEngine) resolveEngine(s.engine, s.lod, &w.resolved, &w.reason, &w.context);
    w.pyramid.reset();
    if (d & kDirtyData) count(&PipelineCounters::volumes);
    d |= kDirtyLOD;
  }
  w.state = s;
  if (d & kDirtyLOD) {
    w.glPacked.reset();
    w.packed.reset();
    w.selection.reset();
    if (w.autoLOD()) {
      if (!w.pyramid) w.pyramid = std::make_unique<BlockPyramid>(*s.ct);
      w.selection = std::make_unique<LODSelection>(selectLOD(*w.pyramid, s.vp, s.lao, s.lod.settings));
      w.packed = std::make_unique<PackedVolume>(*w.pyramid, w.selection->level);
      count(&PipelineCounters::lodSelections);
      if (s.releaseData) releaseData(s);
    }
  }
  if (w.resolved == Engine::GL) {
    try { // the capability check (texture size, GL_OUT_OF_MEMORY) runs on the first upload
      if (w.autoLOD() && !w.glPacked) w.glPacked = std::make_unique<gl::GLPackedTextures>(*w.packed);
      if (!w.autoLOD() && !w.glVolume) w.glVolume = std::make_unique<gl::GLVolumeTexture>(*s.ct);
    } catch (const Error& e) {
      if (s.engine == Engine::GL) throw EnvironmentError(e.what());
      w.glPacked.reset();
      w.glVolume.reset();
      w.context.reset();
      w.resolved = Engine::CPU;
      w.reason = cat("the CPU engine: the GL cannot hold this volume (", e.what(), ")");
    }
  }
  w.resetLAO(); // the pass is built when step(), render() or light() needs it (ensurePass)
  w.generation = gen;
}

// The release-data flag, right after packing: the packed volume needs neither the CT nor the pyramid's data.
void Pipeline::releaseData(State& s) {
  Work& w = *work_;
  w.pyramid->releaseData();
  std::lock_guard<std::mutex> lock(mutex_);
  if (wanted_->ct == s.ct) wanted_->ct.reset(); // unless a new volume is already waiting
  w.state.ct.reset();
  s.ct.reset();
}

void Pipeline::ensurePass() {
  Work& w = *work_;
  if (w.directionCount() > 0) return;
  const State& s = w.state;
  if (w.context) w.context->makeCurrent();
  if (w.resolved == Engine::GL) {
    try { // the passes compile their shaders here: a driver that cannot is a GL failure like the others
      if (w.autoLOD())
        w.glPackedLAO = std::make_unique<gl::GLPackedLAOPass>(*w.glPacked, s.vp, s.lao);
      else
        w.glFull = std::make_unique<gl::GLLAOPass>(*w.glVolume, s.vp, s.lao);
    } catch (const Error& e) {
      if (s.engine == Engine::GL) throw EnvironmentError(e.what());
      w.resetLAO();
      w.glPacked.reset();
      w.glVolume.reset();
      w.context.reset();
      w.resolved = Engine::CPU;
      w.reason = cat("the CPU engine: GL failed to build its LAO pass (", e.what(), ")");
    }
  }
  if (w.resolved == Engine::CPU) {
    if (w.autoLOD())
      w.cpuPacked = std::make_unique<PackedLAO>(*w.packed, s.vp, s.lao, PackedLAOMethod::Fast, s.lod.light);
    else
      w.cpuFull = std::make_unique<LAOReference>(*s.ct, s.vp, s.lao);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.laoRestarts;
}

PipelineProgress Pipeline::step(double seconds, int maxDirections) {
  sync();
  ensurePass();
  Work& w = *work_;
  if (w.context) w.context->makeCurrent();
  PipelineProgress out;
  out.total = w.directionCount();
  const int target = maxDirections > 0 ? std::min(maxDirections, out.total) : out.total;
  const int start = w.directionsDone();
  const auto t0 = std::chrono::steady_clock::now();
  int chunk = 1; // the first direction alone: it measures the cost of one
  LAOComputeOptions o;
  o.threads = w.state.threads;
  o.cancel = &cancel_;
  o.skipEmpty = !w.state.traceAll;
  while (w.directionsDone() < target) {
    const int before = w.directionsDone(), n = std::min(chunk, target - before);
    if (w.state.progress)
      o.progress = [&, before, n](double f) {
        w.state.progress((before - start + f * n) / std::max(1, target - start));
      };
    const auto tk = std::chrono::steady_clock::now();
    if (!w.addDirections(n, o)) {
      out.cancelled = true;
      break;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      counters_.directions += n;
    }
    const double elapsed = secondsSince(t0);
    if (elapsed >= seconds) break;
    chunk = std::max(1, static_cast<int>((seconds - elapsed) / std::max(secondsSince(tk) / n, 1e-9)));
  }
  out.done = w.directionsDone();
  std::lock_guard<std::mutex> lock(mutex_);
  out.cancelled = out.cancelled || generation_ != w.generation;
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
  if (w.snapshot.light && w.snapshot.done == w.directionsDone()) return w.snapshot;
  if (w.context) w.context->makeCurrent();
  w.snapshot.light = std::make_shared<const LightVolume>(w.lightOnGrid());
  w.snapshot.done = w.directionsDone();
  w.snapshot.total = w.directionCount();
  w.snapshot.generation = w.generation;
  return w.snapshot;
}

bool Pipeline::lightSlices(int z0, int z1, glm::vec3* out) {
  Work& w = *work_;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (generation_ != w.generation || w.generation == 0) return false;
  }
  ensurePass();
  if (w.context) w.context->makeCurrent();
  if (w.cpuPacked) {
    w.packed->reconstructFieldSlices(w.cpuPacked->atlasLight(), w.cpuPacked->blockLight(), z0, z1, out);
  } else if (w.glPackedLAO) { // one download for all the slabs of a light
    if (w.downloadedDone != w.glPackedLAO->directionsDone()) {
      w.glPackedLAO->download(&w.downloadedAtlas, &w.downloadedBlocks);
      w.downloadedDone = w.glPackedLAO->directionsDone();
    }
    w.packed->reconstructFieldSlices(w.downloadedAtlas, w.downloadedBlocks, z0, z1, out);
  } else {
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
  if (w.context) w.context->makeCurrent();
  RenderSettings rs = settings;
  if (!rs.threads) rs.threads = w.state.threads;
  rs.validate();
  const bool needLight = rs.shading == Shading::LAO || rs.shading == Shading::LAOPhong;
  const State& s = w.state;
  RGBImage img;
  if (w.cpuFull) {
    img = renderVolume(*s.ct, s.vp, s.lao, needLight ? &w.cpuFull->result() : nullptr, camera, rs, stats);
  } else if (w.cpuPacked) {
    // The first frame of a pass blends per sample: a one-frame run (lao render) never pays for the caches,
    // which cost more than they save on one frame of a large volume. The second makes them, within the
    // memory limit.
    if (!w.packedRenderer || w.packedFrames == 1) {
      w.packedRenderer.reset();
      const std::size_t held = bytesHeld(), limit = wantedMemoryLimit();
      const std::size_t room = w.packedFrames == 0 ? 0 : limit > held ? limit - held : 0;
      w.packedRenderer = std::make_unique<PackedRenderer>(*w.packed, s.vp, s.lao, w.cpuPacked.get(), room);
    } else if (w.packedRendererDone != w.cpuPacked->directionsDone()) {
      w.packedRenderer->updateLight(*w.cpuPacked);
    }
    ++w.packedFrames;
    w.packedRendererDone = w.cpuPacked->directionsDone();
    img = w.packedRenderer->render(camera, rs, stats);
  } else {
    if (!w.glRender)
      w.glRender = w.glFull ? std::make_unique<gl::GLRenderPass>(*w.glVolume, s.vp, s.lao)
                            : std::make_unique<gl::GLRenderPass>(*w.glPacked, s.vp, s.lao);
    img = w.glFull ? w.glRender->render(camera, rs, needLight ? w.glFull.get() : nullptr)
                   : w.glRender->render(camera, rs, needLight ? w.glPackedLAO.get() : nullptr);
    if (stats) stats->samples = 0; // not counted on the GPU
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.renders;
  return img;
}

void Pipeline::prepare() {
  sync();
  // On GL the pass is built (its shaders compiled) here, so a GL failure settles the engine now.
  if (work_->resolved == Engine::GL) ensurePass();
}

int Pipeline::directionCount() {
  sync();
  ensurePass();
  return work_->directionCount();
}

Engine Pipeline::engine() const {
  return work_->resolved;
}
const std::string& Pipeline::engineReason() const {
  return work_->reason;
}
std::string Pipeline::renderer() const {
  return work_->context ? work_->context->info().renderer : std::string("CPU");
}
const LODSelection* Pipeline::lodSelection() const {
  return work_->selection.get();
}

double Pipeline::raySamples() const {
  const Work& w = *work_;
  if (w.cpuFull) return w.cpuFull->raySamples();
  if (w.cpuPacked) return w.cpuPacked->raySamples();
  if (w.glFull) return w.glFull->raySamplesPerDirection() * w.glFull->directionsDone(); // upper bound
  return 0.0;
}

std::size_t Pipeline::wantedMemoryLimit() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return wanted_->memoryLimit;
}

std::size_t Pipeline::bytesHeld() const {
  const Work& w = *work_;
  std::size_t n = w.state.ct ? w.state.ct->voxels.size() * sizeof(std::int16_t) : 0;
  if (w.pyramid) n += w.pyramid->bytes();
  if (w.packed) n += w.packed->bytes();
  if (w.cpuPacked) n += w.cpuPacked->lightBytes();
  if (w.packedRenderer) n += w.packedRenderer->cacheBytes();
  return n;
}

std::size_t Pipeline::pointsTraced() const {
  const Work& w = *work_;
  if (w.cpuPacked) return w.cpuPacked->texelCount();
  if (w.packed)
    return static_cast<std::size_t>(w.packed->atlasSize().x) * w.packed->atlasSize().y *
           w.packed->atlasSize().z;
  return w.state.ct ? w.state.ct->geometry.voxelCount() : 0;
}

} // namespace lao
