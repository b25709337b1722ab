#include "LAOPipeline/PassFactory.h"

#include "LAOCore/Error.h"
#include "LAOPipeline/PassImpl.h"

namespace lao {
namespace {
bool softwareRenderer(const std::string& renderer) {
  for (const char* sw : {"llvmpipe", "softpipe", "SwiftShader", "swrast"})
    if (renderer.find(sw) != std::string::npos) return true;
  return false;
}
bool autoLOD(const PassInputs& in) {
  return in.lod.mode == LODMode::Auto;
}
} // namespace

EngineResources::~EngineResources() {
  makeCurrent();
  dropTextures();
}

void EngineResources::makeCurrent() const {
  if (context) context->makeCurrent();
}

void EngineResources::dropTextures() {
  glPacked.reset();
  packed.reset();
  glVolume.reset();
}

void EngineResources::fallBack(Engine asked, const std::string& why, const std::string& error) {
  if (asked == Engine::GL) throw EnvironmentError(error); // forced GL the machine cannot run: exit 2
  glPacked.reset();
  glVolume.reset();
  context.reset();
  resolved = Engine::CPU;
  reason = cat("the CPU engine: ", why, " (", error, ")");
}

void resolveEngine(Engine asked, const LODOptions& lod, EngineResources& r) {
  r.context.reset();
  r.resolved = Engine::CPU;
  if (asked == Engine::CPU) {
    r.reason = "the CPU engine, as chosen";
    return;
  }
  if (asked == Engine::Auto && lod.light.on()) {
    r.reason = "the CPU engine: light LOD runs on the CPU only";
    return;
  }
  try {
    r.context = gl::HeadlessContext::create();
  } catch (const Error& e) {
    r.fallBack(asked, "GL unavailable", e.what());
    return;
  }
  const gl::GLInfo info = r.context->info(); // a copy: the context may be released below
  if (asked == Engine::Auto && softwareRenderer(info.renderer) && !gl::softwareGLAsGPU()) {
    r.context.reset();
    r.reason = cat("the CPU engine: OpenGL is software rendering (", info.renderer,
                   "), where the CPU engine is faster; engine gl forces GL");
    return;
  }
  r.resolved = Engine::GL;
  r.reason = cat("GL: OpenGL ", info.version, " on ", info.renderer, " (", info.platform, ")");
}

bool buildResolution(const PassInputs& in, EngineResources& r) {
  r.glPacked.reset();
  r.packed.reset();
  r.selection.reset();
  if (!autoLOD(in)) return false;
  if (!r.pyramid && in.ct) r.pyramid = std::make_unique<BlockPyramid>(*in.ct);
  if (!r.pyramid) { // streamed: the pyramid within what the atlases (1.4 x the budget, as counted) leave
    const double atlases = 1.4 * double(in.lod.settings.budgetBytes);
    const std::size_t none = std::numeric_limits<std::size_t>::max(),
                      room = in.memoryLimit == none ? none
                             : double(in.memoryLimit) > atlases
                                 ? static_cast<std::size_t>(double(in.memoryLimit) - atlases)
                                 : 0;
    r.pyramid = std::make_unique<BlockPyramid>(in.source, room);
  }
  r.selection = std::make_unique<LODSelection>(selectLOD(*r.pyramid, in.vp, in.lao, in.lod.settings));
  // On GL the atlas's x and y fit one 3D texture; its depth is split into several (GLPackedTextures).
  int side = 0;
  if (r.resolved == Engine::GL) {
    r.makeCurrent();
    side = gl::max3DTextureSide();
  }
  r.packed = std::make_unique<PackedVolume>(*r.pyramid, r.selection->level, side);
  return true;
}

void uploadForEngine(const PassInputs& in, EngineResources& r) {
  if (r.resolved != Engine::GL) return;
  try { // the capability check (texture size, GL_OUT_OF_MEMORY) runs on the first upload
    if (autoLOD(in) && !r.glPacked) r.glPacked = std::make_unique<gl::GLPackedTextures>(*r.packed);
    if (!autoLOD(in) && !r.glVolume) r.glVolume = std::make_unique<gl::GLVolumeTexture>(*in.ct);
  } catch (const Error& e) {
    r.fallBack(in.asked, "the GL cannot hold this volume", e.what());
  }
}

bool buildsPassToPrepare(const EngineResources& r) {
  return r.resolved == Engine::GL;
}

std::unique_ptr<LAOPass> makePass(const PassInputs& in, EngineResources& r) {
  r.makeCurrent();
  if (r.resolved == Engine::GL) {
    try { // the passes compile their shaders here: a driver that cannot is a GL failure like the others
      return autoLOD(in) ? makeGLPackedPass(in, *r.glPacked) : makeGLFullPass(in, *r.glVolume);
    } catch (const Error& e) {
      r.fallBack(in.asked, "GL failed to build its LAO pass", e.what());
    }
  }
  return autoLOD(in) ? makeCPUPackedPass(in, *r.packed) : makeCPUFullPass(in);
}

} // namespace lao
