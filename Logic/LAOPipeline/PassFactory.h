#pragma once
// The factory of LAO passes and their renderers (LAOPass.h), and the only place that tests the engine and
// the LOD mode: which engine runs (and why, in words), what the LOD level builds (selection and packing with
// auto LOD), what the GL needs uploaded, and which pass lights the volume. Every GL failure of engine auto
// falls back to the CPU here, with its reason; with engine gl it is a lao::EnvironmentError. Private to the
// pipeline library.
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LODSelection.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/Settings.h"
#include "LAOGL/GLContext.h"
#include "LAOGL/GLVolumeTextures.h"
#include "LAOPipeline/LAOPass.h"

#include <limits>
#include <memory>
#include <string>

namespace lao {

// What a pass reads: the applied state.
struct PassInputs {
  const Volume* ct = nullptr; // null once released (auto LOD, release-data flag) or when streamed
  std::shared_ptr<const VolumeSource> source; // a volume read slab by slab (auto LOD), instead of ct
  VolumeProperty vp;
  LAOParameters lao;
  LODOptions lod;
  Engine asked = Engine::Auto;
  bool traceAll = false; // CPU full LOD: trace the voxels no visible cell reads too
  // The pipeline's memory limit: the CPU packed pass traces without its field (2 B a voxel) when that
  // does not fit beside what the pipeline holds (PackedLAOMethod::Exact, slower).
  std::size_t memoryLimit = std::numeric_limits<std::size_t>::max();
};

// What the engine, data and LOD levels build, shared by the passes and renderers. GL objects are declared
// after the context so they are released first.
struct EngineResources {
  Engine resolved = Engine::CPU;
  std::string reason = "not started";
  std::unique_ptr<gl::HeadlessContext> context;
  std::unique_ptr<BlockPyramid> pyramid; // auto LOD
  std::unique_ptr<gl::GLVolumeTexture> glVolume;
  std::unique_ptr<LODSelection> selection; // auto LOD
  std::unique_ptr<PackedVolume> packed;    // auto LOD
  std::unique_ptr<gl::GLPackedTextures> glPacked;

  ~EngineResources();
  void makeCurrent() const;
  void dropTextures(); // the data level's GL and packed objects (the passes read them: drop those first)
  // Falls back to the CPU engine, releasing every GL object, with engine auto; throws EnvironmentError
  // with engine gl.
  void fallBack(Engine asked, const std::string& why, const std::string& error);
};

// The engine level: resolves `asked` (auto: GL unless it is missing, software rendering, or light LOD on).
void resolveEngine(Engine asked, const LODOptions& lod, EngineResources& r);
// The LOD level: with auto LOD, the pyramid (made once per volume), the selection and the packed volume;
// with full LOD, nothing. Returns whether it selected and packed.
bool buildResolution(const PassInputs& in, EngineResources& r);
// What the resolved GL engine needs on the GPU (the capability checks run on this first upload).
void uploadForEngine(const PassInputs& in, EngineResources& r);
// Whether Pipeline::prepare() builds the pass: on GL, where building compiles the shaders and may fail.
bool buildsPassToPrepare(const EngineResources& r);
// The pass of the resolved engine and the resolution, at zero directions.
std::unique_ptr<LAOPass> makePass(const PassInputs& in, EngineResources& r);

} // namespace lao
