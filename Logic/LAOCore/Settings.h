#pragma once
// lao::Settings: everything a user can change in any front end (the `lao` CLI, the viewer, the 3D Slicer
// module): the LAO parameters plus multiresolution, engine, slice subdivision and the render settings.
// Each member is one row of the field table (ParameterTable.h), which gives its name, range, default (the
// value here), unit, help, widget hint and what the pipeline redoes when it changes; the front ends and
// the MRML node loop over the rows, so this header is the only other place a setting is written.
#include "LAOCore/Camera.h"
#include "LAOCore/LAOParameters.h"
#include "LAOCore/LODSelection.h"
#include "LAOCore/Renderer.h"

#include <string>

namespace lao {

// cpu: the CPU engine; gl: OpenGL 4.3 compute (headless EGL); auto: gl unless the OpenGL is a software
// rasterizer (the CPU engine is faster there) or the capability check fails.
enum class Engine { Auto, CPU, GL };
const char* toString(Engine e);
Engine parseEngine(const std::string& s); // throws lao::Error naming the value and the choices

enum class LODMode { Full, Auto };

struct LODOptions {
  LODMode mode = LODMode::Full;
  LODSettings settings; // budget (auto only)
  LightLOD light;       // CPU engine with auto LOD only
  bool operator==(const LODOptions& o) const;
};

// How a render sample reads the light grid (RenderSettings::quadraticLight).
enum class LightRead { Quadratic, Linear };

struct Settings {
  Settings() = default;
  explicit Settings(const LAOParameters& p) : lao(p) {} // those parameters, every other row its default
  LAOParameters lao;
  LODMode lodMode = LODMode::Full;
  double lodBudgetMB = 256.0; // auto LOD: the packed CT and light atlases
  double lightLOD = -1.0; // auto LOD, CPU engine: block contrast up to which light is interpolated; < 0 off
  Engine engine = Engine::Auto;
  int sliceSubdivision = 0; // 0 = auto (Volume.h, sliceSubdivision())
  double maxMemoryMB = 0.0; // 0 = auto: kAutoMemoryShare of the physical memory (memoryLimitBytes())
  Shading shading = Shading::LAOPhong;
  double renderStep = 0.5; // RenderSettings::stepFactor
  double exposure = 2.0;
  bool renderEmission = true;
  LightRead lightRead = LightRead::Quadratic;
  bool jitter = true;
  Projection projection = Projection::Orthographic;

  LODOptions lod() const;
  // What a run may hold: maxMemoryMB, or auto's share of the physical memory. Every front end refuses,
  // from the header and before any allocation, a volume whose run would need more, and the pipeline
  // keeps its caches within it (Pipeline::setMemoryLimit).
  static constexpr double kAutoMemoryShare = 0.5;
  std::size_t memoryLimitBytes() const;
  void setLOD(const LODOptions& lod); // budget 0 (no limit) is kept as the largest budget
  // base's size, background and threads with these settings' shading, step, exposure, emission, read, jitter.
  RenderSettings render(RenderSettings base = {}) const;
  void setRender(const RenderSettings& rs); // the inverse: those six from rs

  // Loops over the field table, like LAOParameters' own.
  void validate() const; // every row's range, then the rules across rows
  AttributeMap toAttributes() const;
  static Settings fromAttributes(const AttributeMap& m, const Settings& base); // missing keys keep base's
  bool operator==(const Settings& o) const;
  bool operator!=(const Settings& o) const { return !(*this == o); }
};

} // namespace lao
