#include "Commands.h"

#include "LAOCore/Classification.h"
#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOError.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/Phantom.h"
#include "LAOCore/Renderer.h"
#include "LAOIO/DicomSeriesReader.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "Options.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

namespace fs = std::filesystem;

namespace lao::cli {

namespace {
// What each command parses into (Options.h declares the shared groups and their checks).
struct InfoArgs {
  InputOptions input;
  LAOOptions lao;
  bool laoError = false;
  LAOErrorOptions error;
};
struct ComputeArgs {
  InputOptions input;
  LAOOptions lao;
  std::string output;
  bool allVoxels = false;
};
struct RenderArgs {
  InputOptions input;
  LAOOptions lao;
  std::string output, view = "anterior", size, light, background;
  std::string fit = "tissue";
  double zoom = 1.0;
  std::string renderer = "own";
};
struct PresetsArgs {
  std::string slicerPresets;
};
struct PhantomArgs {
  std::string output;
  std::string size = "128";
};
struct ConvertArgs {
  InputOptions input;
  std::string output;
};
struct CompareArgs {
  std::vector<std::string> images;
};

// Slices of the light written at a time by lao compute: a block row of the packed volume (16 slices).
constexpr int kSlabSlices = 16;

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

// The measured cost of each command per voxel (Options.h, CommandCost; BENCHMARKS.md, "Memory").
// --lod auto adds the atlases: the budget counts 10 B a texel (int16 CT, RGBA16F light), the CPU engine
// holds 14 (float RGB light).
// lao compute writes a .nrrd slab by slab (a .mha from the light on the whole grid: 12 B a voxel and ITK's
// copy).
// Read slab by slab (streamed): no CT; from the header only the block statistics (0.01 B a voxel) and the
// atlases: the pyramid's samples and histograms (up to 0.8 B a voxel, nothing for uniform blocks) are
// counted as they are read, and the read stops in one line past what the atlases leave of --max-memory
// (BlockPyramid). The CPU packed pass adds its field (2 B a voxel) only where --max-memory leaves room for
// it, and traces by the exact method otherwise (Pipeline::passMethod).
CommandCost costOf(const char* command, const LAOOptions& o, const std::string& output = {},
                   bool streamed = false) {
  const bool packed = o.packed();
  const double atlases = 1.4 * o.budgetMB() * 1048576.0;
  constexpr double kStreamed = 0.01; // the block statistics
  if (streamed && std::string(command) == "info") return {"lao info read slab by slab", kStreamed, atlases};
  if (streamed && std::string(command) == "compute")
    return {"lao compute --lod auto read slab by slab", kStreamed, atlases};
  if (streamed) return {"lao render --lod auto read slab by slab", kStreamed, atlases};
  if (std::string(command) == "info") return {"lao info", 4};
  if (std::string(command) == "compute" && !packed) return {"lao compute --lod full", 64};
  if (std::string(command) == "compute")
    return lowerExtension(output) == ".nrrd" ? CommandCost{"lao compute --lod auto", 3, atlases}
                                             : CommandCost{"lao compute --lod auto to .mha", 36, atlases};
  return packed ? CommandCost{"lao render --lod auto", 3, atlases} : CommandCost{"lao render --lod full", 27};
}

void refuseOverwritingInput(const std::string& input, const std::string& output) {
  std::error_code ec;
  const fs::path in = fs::weakly_canonical(input, ec), out = fs::weakly_canonical(output, ec);
  if (in == out) throw Error(cat("output '", output, "' is the input: choose another output path"));
  if (fs::is_directory(in) && out.parent_path() == in)
    throw Error(cat("output '", output, "' would be written into the input DICOM folder '", input,
                    "': choose another folder"));
  if (!out.parent_path().empty() && !fs::is_directory(out.parent_path()))
    throw Error(cat("output folder '", out.parent_path().string(), "' does not exist"));
  checkWritable(output);
}

std::string lodSummary(const LODSelection& sel) {
  const auto& h = sel.histogram;
  return cat("LOD: blocks 16^3 ", h[0], ", 8^3 ", h[1], ", 4^3 ", h[2], ", 2^3 ", h[3], ", 1^3 ", h[4],
             ", empty ", h[5], "; ", sel.bytes / 1048576.0, " of ", sel.fullBytes / 1048576.0,
             " MiB (reduction ", sel.reduction, "x), estimated TF error ", sel.error);
}

// The pipeline for one command: the volume, the preset's TFs, the LAO and LOD settings and the engine.
void configure(Pipeline& p, std::shared_ptr<const Volume> ct, const Setup& s,
               std::shared_ptr<const VolumeSource> source = nullptr) {
  p.setThreads(s.threads);
  p.setReleaseDataFlag(s.releaseData);
  p.setMemoryLimit(s.memoryLimit);
  p.setEngine(s.engine);
  p.setLOD(s.lod);
  if (source)
    p.setVolumeSource(std::move(source));
  else
    p.setVolume(std::move(ct));
  p.setVolumeProperty(s.preset.volumeProperty);
  LAOParameters first = s.preset.lao;
  if (s.clipFrom) first.clipPlanes = *s.clipFrom; // the move to s.preset.lao's planes comes in computeLAO
  p.setParameters(first);
  const auto t0 = std::chrono::steady_clock::now();
  p.prepare();
  if (p.engine() == Engine::CPU && s.engine != Engine::CPU) std::cerr << "lao: " << p.engineReason() << "\n";
  if (s.verbose) std::cerr << "engine: " << p.engineReason() << "\n";
  if (p.lodSelection())
    std::cerr << lodSummary(*p.lodSelection()) << "; selected and packed in " << secondsSince(t0) << " s\n";
}

// --clip-from: the light is complete for those planes; the move to the preset's and --clip's re-lights the
// region it reaches (or restarts, saying why), timed apart: the pipeline path of a viewer's plane drag.
void moveClipPlanes(Pipeline& p, const Setup& s, int n) {
  const PipelineCounters c0 = p.counters();
  const auto t0 = std::chrono::steady_clock::now();
  p.setParameters(s.preset.lao);
  p.computeAll(n);
  const PipelineCounters c1 = p.counters();
  if (c1.regionUpdates > c0.regionUpdates) {
    const double points = static_cast<double>(c1.regionPoints - c0.regionPoints);
    std::cerr << cat("LAO move to --clip's planes: region update, ", points, " points re-lit (",
                     100.0 * points / std::max<std::size_t>(1, p.pointsTraced()), "% of the pass's) in ",
                     secondsSince(t0), " s\n");
  } else {
    std::cerr << cat("LAO move to --clip's planes: full restart (", p.regionRestartReason(), ") in ",
                     secondsSince(t0), " s\n");
  }
}

// Runs the LAO pass (all directions, or the first --progressive), with a progress bar and a summary line.
void computeLAO(Pipeline& p, const Setup& s) {
  const bool packed = s.lod.mode == LODMode::Auto, gl = p.engine() == Engine::GL;
  const std::string what = cat(gl ? "GL" : "CPU", packed ? ", packed" : "");
  auto t0 = std::chrono::steady_clock::now();
  const int total = p.directionCount();
  const int n = s.progressive ? std::min(s.progressive, total) : total;
  ProgressBar bar(cat("LAO, ", what, " (", n, " of ", total, " rays, R ", s.preset.lao.radius, " mm)"));
  p.setProgressCallback([&](double f) { bar(f); });
  PipelineProgress done = p.computeAll(n);
  bar(1.0);
  p.setProgressCallback({});
  const std::string method = p.passMethod();
  std::cerr << cat("LAO (", what, method.empty() ? "" : ", ", method, "): ", done.done, " directions over ",
                   p.pointsTraced(), " points",
                   p.raySamples() > 0 ? cat(", ", p.raySamples() / 1e6, " M ray samples") : std::string(),
                   " in ", secondsSince(t0), s.clipFrom ? " s for --clip-from's planes" : " s", " on ",
                   p.renderer(), "\n");
  if (s.clipFrom) moveClipPlanes(p, s, n);
}

std::string statisticsText(const ErrorStatistics& e) {
  return cat("RMS ", e.rms, " (", 100.0 * e.rms, "%), p95 ", e.p95, ", max ", e.max);
}

void printLAOError(const Volume& ct, const Setup& s, const LAOErrorOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const LAOErrorReport r = measureLAOError(ct, s.preset.volumeProperty, s.preset.lao, o);
  std::cout << cat("LAO error:  ", r.directions, " vs ", r.referenceDirections, " rays at ", r.samples.size(),
                   " of ", r.visibleVoxels, " visible voxels (seed ", o.seed, ", ", secondsSince(t0),
                   " s)\n");
  std::cout << "  |dA|      " << statisticsText(r.light) << "; mean A " << r.meanLight << "\n";
  std::cout << "  |dY|      " << statisticsText(r.luminance) << " (drawn luminance, exposure " << o.exposure
            << ")\n";
}

// ---- the commands ----------------------------------------------------------------------------------------

void runInfo(const InfoArgs& a) {
  if (a.input.inputs.size() == 1 && fs::is_directory(a.input.inputs[0])) {
    const auto series = listDicomSeries(a.input.inputs[0]);
    std::cout << "DICOM series in " << a.input.inputs[0] << ":\n";
    for (const DicomSeriesInfo& s : series)
      std::cout << "  " << s.uid << "  " << s.modality << "  " << s.sliceCount << " slices  " << s.columns
                << "x" << s.rows << "  \"" << s.description << "\"\n";
  }
  // Streamed when it can be (a volume beyond memory): --lao-error traces the volume itself.
  std::shared_ptr<const VolumeSource> source =
      a.laoError ? nullptr : streamedInput(a.input, costOf("info", a.lao, {}, true), a.lao.verbose);
  std::shared_ptr<const Volume> ct;
  LoadedVolume v;
  if (!source) {
    v = load(a.input, costOf("info", a.lao));
    ct = std::make_shared<const Volume>(std::move(v.volume)); // shared with the pipeline, not copied
  }
  const Geometry g = source ? source->geometry() : ct->geometry;
  Setup s = makeSetup(a.lao, g);
  s.lod.mode = LODMode::Auto; // the summary of what --lod auto would choose
  s.lod.light = {};
  s.engine = Engine::CPU;
  Pipeline p;
  configure(p, ct, s, source);
  const HURange r = p.range();
  std::cout << "source:     " << (source ? cat(source->describe(), " (read slab by slab)") : v.source)
            << "\n";
  if (!v.seriesUid.empty())
    std::cout << "series:     " << v.seriesUid << " (" << v.modality << ") \"" << v.description << "\"\n";
  std::cout << cat("dimensions: ", g.dims.x, " x ", g.dims.y, " x ", g.dims.z, " voxels (",
                   g.voxelCount() * 2 / 1048576.0, " MiB as int16", source ? ", never held whole" : "",
                   ")\n");
  std::cout << cat("spacing:    ", g.spacing.x, " x ", g.spacing.y, " x ", g.spacing.z, " mm\n");
  std::cout << cat("origin:     ", g.origin.x, ", ", g.origin.y, ", ", g.origin.z,
                   " mm (LPS; RAS = ", -g.origin.x, ", ", -g.origin.y, ", ", g.origin.z, ")\n");
  for (int c = 0; c < 3; ++c)
    std::cout << cat(c == 0 ? "direction:  " : "            ", "axis ", "ijk"[c], " = (", g.direction[c].x,
                     ", ", g.direction[c].y, ", ", g.direction[c].z, ") LPS\n");
  std::cout << cat("HU range:   ", r.lo, " .. ", r.hi, "\n");
  std::cout << cat("preset:     ", s.preset.name, " (", s.preset.source, ")\n");
  std::cout << lodSummary(*p.lodSelection()) << " (budget " << s.lod.settings.budgetBytes / 1048576.0
            << " MiB)\n";
  if (a.laoError) printLAOError(*ct, s, a.error);
}

void runCompute(const ComputeArgs& a) {
  if (a.output.empty()) throw Error("compute needs -o FILE for the incident-light volume");
  if (a.input.inputs.size() == 1) refuseOverwritingInput(a.input.inputs[0], a.output);
  // With auto LOD a raw NRRD or MetaImage is read slab by slab, never whole (volumes beyond memory).
  const bool autoLOD = LAOOptions(a.lao).packed();
  std::shared_ptr<const VolumeSource> source =
      autoLOD ? streamedInput(a.input, costOf("compute", a.lao, a.output, true), a.lao.verbose) : nullptr;
  LoadedVolume v;
  if (!source) v = load(a.input, costOf("compute", a.lao, a.output));
  const Geometry grid = source ? source->geometry() : v.volume.geometry;
  Setup s = makeSetup(a.lao, grid);
  s.releaseData = true; // nothing below reads the CT again
  s.memoryLimit = a.input.maxMemoryBytes();
  if (a.allVoxels && s.lod.mode == LODMode::Auto)
    throw Error("--all-voxels traces the full-resolution grid: it works with --lod full only");
  Pipeline p;
  p.setTraceAllVoxels(a.allVoxels);
  configure(p, source ? nullptr : std::make_shared<const Volume>(std::move(v.volume)), s, source);
  computeLAO(p, s);
  // Says in the file whether every voxel was traced (readers of the light outside a renderer need it).
  const AttributeMap keys = {{"lao_traced", p.tracesAllVoxels()
                                                ? "all voxels"
                                                : "voxels a visible cell reads; the others hold "
                                                  "1.0 (lao compute --all-voxels traces every voxel)"}};
  if (lowerExtension(a.output) == ".nrrd") {
    // Slab by slab (packed: interblock interpolation of each block row), never the whole grid at once.
    writeLightVolumeSlabs(
        grid, kSlabSlices,
        [&](int z0, int z1, glm::vec3* out) {
          if (!p.lightSlices(z0, z1, out)) throw Error("the LAO light changed while it was written");
        },
        a.output, keys);
  } else {
    writeLightVolume(*p.light().light, a.output, keys); // on the CT grid
  }
  std::cerr << "wrote " << a.output << "\n";
}

// The CT to render and the --lao light, if given. The light fixes the grid: with --slice-subdivision auto
// the CT's slices are subdivided as the light's were (lao compute may have chosen fewer under its own
// --max-memory).
LoadedVolume loadForRender(const RenderArgs& a, LightVolume* light) {
  InputOptions input = a.input;
  const bool matchLight = !a.light.empty() && input.sliceSubdivision() == 0;
  if (matchLight) input.fields["sliceSubdivision"] = "1";
  LoadedVolume v = load(input, costOf("render", a.lao));
  if (!a.light.empty()) *light = readLightVolume(a.light);
  if (matchLight && v.volume.dims().z > 1) {
    const int gaps = v.volume.dims().z - 1, n = (light->dims().z - 1) / gaps;
    if (n > 1 && n <= 4 && gaps * n + 1 == light->dims().z) v.volume = subdivideSlices(v.volume, n);
  }
  return v;
}

void runRender(const RenderArgs& a) {
  if (a.output.empty()) throw Error("render needs -o FILE for the PNG image");
  if (a.input.inputs.size() == 1) refuseOverwritingInput(a.input.inputs[0], a.output);
  RenderSettings rs;
  // vtk-shade: VTK's own gradient shading of the CT without LAO (3D Slicer's default look, the peer).
  const bool vtkShade = a.renderer == "vtk-shade", vtkRenderer = a.renderer == "vtk" || vtkShade;
  if (const auto sh = a.lao.fields.find("shading");
      vtkShade && sh != a.lao.fields.end() && parseShading(sh->second) != Shading::Phong)
    throw Error(cat("--shading '", sh->second, "': --renderer vtk-shade draws VTK's own phong shading only"));
  if (!a.size.empty()) {
    const glm::ivec2 size = parseSize(a.size);
    rs.width = size.x;
    rs.height = size.y;
  }
  if (!a.background.empty()) rs.background = parseColor(a.background);
  const ViewPreset view = parseViewPreset(a.view);
  if (vtkRenderer) requireVTKRenderer(); // before any work: no X server is one line and exit 2
  LightVolume light;
  // The own renderer with auto LOD reads a raw NRRD or MetaImage slab by slab (volumes beyond memory).
  const std::shared_ptr<const VolumeSource> source =
      !vtkRenderer && a.light.empty() && a.lao.packed()
          ? streamedInput(a.input, costOf("render", a.lao, {}, true), a.lao.verbose)
          : nullptr;
  // One copy of the CT for the whole run otherwise: the pipeline shares it (1.2 GB for 1024 x 1024 x 600).
  auto ct = source ? nullptr : std::make_shared<const Volume>(std::move(loadForRender(a, &light).volume));
  const Geometry grid = source ? source->geometry() : ct->geometry;
  Setup s = makeSetup(a.lao, grid);
  rs = s.settings.render(rs); // shading, --step, --exposure, --light-read, jitter, emission
  if (vtkShade) rs.shading = Shading::Phong;
  s.releaseData = !vtkRenderer; // VTK draws the CT itself; the own renderer reads the packed volume only
  s.memoryLimit = a.input.maxMemoryBytes();
  rs.threads = s.threads;
  rs.validate();
  const bool needLight = !vtkShade && (rs.shading == Shading::LAO || rs.shading == Shading::LAOPhong);
  // The view frames the tissue the TF shows (the scanned box when it shows nothing, or with --fit volume).
  glm::ivec3 lo(0), hi = grid.dims - 1;
  if (a.fit == "tissue" && source) visibleIndexBox(*source, s.preset.volumeProperty, &lo, &hi);
  if (a.fit == "tissue" && !source) visibleIndexBox(*ct, s.preset.volumeProperty, &lo, &hi);
  const Camera cam = Camera::fitBox(view, grid, s.settings.projection, lo, hi,
                                    static_cast<double>(rs.width) / rs.height, 0.02, a.zoom);
  RenderStats stats;
  RGBImage img;
  const auto t0 = std::chrono::steady_clock::now();
  if (!a.light.empty()) { // a precomputed light: the CPU renderer on the full-resolution CT
    if (s.lod.mode == LODMode::Auto)
      throw Error("--lao (a full-resolution light volume) works with --lod full only");
    if (!light.geometry.sameGrid(ct->geometry, 1e-4))
      throw Error(cat("--lao '", a.light, "' is on another grid than the CT (", light.geometry.dims.x, "x",
                      light.geometry.dims.y, "x", light.geometry.dims.z,
                      "): compute it from the same input with the same --slice-subdivision"));
    if (vtkRenderer)
      img = renderWithVTK(*ct, s.preset, needLight ? &light : nullptr, cam, rs, vtkShade);
    else
      img = renderVolume(*ct, s.preset.volumeProperty, s.preset.lao, needLight ? &light : nullptr, cam, rs,
                         &stats);
  } else {
    Pipeline p;
    configure(p, ct, s, source);
    if (!vtkRenderer) ct.reset(); // with --lod auto the pipeline has released its own: the CT is freed
    if (needLight) computeLAO(p, s);
    if (vtkRenderer) {
      const LightSnapshot light = needLight ? p.light() : LightSnapshot{};
      img = renderWithVTK(*ct, s.preset, light.light.get(), cam, rs, vtkShade);
    } else {
      img = p.render(cam, rs, &stats);
    }
  }
  const double sec = secondsSince(t0);
  std::cerr << cat("render: ", rs.width, "x", rs.height, " ", toString(rs.shading), ", ", stats.samples / 1e6,
                   " M samples in ", sec, " s\n");
  writePng(img, a.output);
  std::cerr << "wrote " << a.output << "\n";
}

void runPresets(const PresetsArgs& a) {
  PresetSearch search;
  search.slicerPresetsXml = a.slicerPresets;
  const std::string dir = defaultBuiltinPresetDir();
  std::cout << "built-in (" << dir << "):\n";
  std::error_code ec;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const Preset p = readPresetJson(f.string());
    std::cout << "  " << f.stem().string() << "  - " << p.name
              << (p.lao.emission.enabled ? " (emission)" : "") << "\n";
  }
  const std::string xml =
      search.slicerPresetsXml.empty() ? defaultSlicerPresetsXml() : search.slicerPresetsXml;
  if (xml.empty()) {
    std::cout
        << "3D Slicer presets: presets.xml not found (set LAO_SLICER_PRESETS or pass --slicer-presets)\n";
    return;
  }
  std::vector<std::string> skipped;
  const std::vector<Preset> slicer = readSlicerPresetsXml(xml, &skipped);
  std::cout << "3D Slicer (" << xml << "):\n ";
  for (const Preset& p : slicer) std::cout << " " << p.name;
  std::cout << "\n";
  for (const std::string& s : skipped) std::cout << "  skipped " << s << "\n";
}

void runCompare(const CompareArgs& a) {
  if (a.images.size() != 2) throw Error(cat("compare needs two PNG files, got ", a.images.size()));
  const RGBImage x = readPng(a.images[0]), y = readPng(a.images[1]);
  if (x.width != y.width || x.height != y.height)
    throw Error(cat("'", a.images[1], "' is ", y.width, "x", y.height, ": expected the size of '",
                    a.images[0], "', ", x.width, "x", x.height));
  int worst = 0;
  for (std::size_t i = 0; i < x.rgb.size(); ++i) worst = std::max(worst, std::abs(x.rgb[i] - y.rgb[i]));
  std::cout << cat("PSNR ", psnr(x, y), " dB, largest channel difference ", worst, " of 255\n");
}

void runPhantom(const PhantomArgs& a) {
  if (a.output.empty()) throw Error("phantom needs -o FILE");
  const glm::ivec3 dims = parsePhantomSize(a.size);
  if (writesSlabs(a.output)) { // raw .nrrd or .mha, 32 M voxels (64 MB) at a time: any size fits in memory
    const Geometry g = headPhantomGeometry(dims);
    const std::size_t plane = static_cast<std::size_t>(dims.x) * dims.y;
    const int slab = static_cast<int>(std::max<std::size_t>(1, (std::size_t(32) << 20) / plane));
    writeVolumeSlabs(
        g, slab, [&](int z0, int z1, std::int16_t* out) { headPhantomSlices(g, z0, z1, out); }, a.output);
  } else {
    writeVolume(makeHeadPhantom(dims), a.output);
  }
  std::cerr << "wrote " << a.output << "\n";
}

// The CT as read (DICOM series in HU, LPS geometry), for tools without a DICOM reader of this quality:
// ParaView's LAO Light filter reads the raw NRRD piece by piece.
void runConvert(const ConvertArgs& a) {
  if (a.output.empty()) throw Error("convert needs -o FILE");
  if (a.input.inputs.size() == 1) refuseOverwritingInput(a.input.inputs[0], a.output);
  const LoadedVolume v = load(a.input, {"the volume", 2.0});
  const Geometry& g = v.volume.geometry;
  if (writesSlabs(a.output)) { // raw: readers reach any slab by its offset (ParaView's, piece by piece)
    const std::size_t plane = static_cast<std::size_t>(g.dims.x) * g.dims.y;
    writeVolumeSlabs(
        g, 64,
        [&](int z0, int z1, std::int16_t* out) {
          std::copy(v.volume.voxels.begin() + z0 * plane, v.volume.voxels.begin() + z1 * plane, out);
        },
        a.output);
  } else {
    writeVolume(v.volume, a.output);
  }
  std::cerr << cat("wrote ", a.output, ": ", g.dims.x, " x ", g.dims.y, " x ", g.dims.z, " voxels\n");
}

template <typename E> std::vector<std::string> names(std::initializer_list<E> values) { // their saved names
  std::vector<std::string> v;
  for (E e : values) v.push_back(toString(e));
  return v;
}

// ---- the declarations: options, their checks and help ------------------------------------------------

void addInfo(CLI::App& app) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* c = addCommand(
      app, "info", "series, geometry and HU range of a DICOM folder or volume file", "<input>",
      "Prints the DICOM series found, the volume geometry (LPS), the HU range and the multiresolution "
      "level-of-detail histogram and data reduction the preset's TF gives under --budget; with --lao-error, "
      "how "
      "far the preset's ray set is from 642 directions on a seeded sample of drawn voxels.");
  addInputOptions(*c, a->input);
  addLAOOptions(*c, a->lao);
  c->add_flag(
       "--lao-error", a->laoError,
       "trace a seeded sample of visible voxels (own TF opacity > 0) with the preset's ray set and with "
       "642 directions on the full-resolution CT, and print RMS, 95th percentile and max of |dA| and of "
       "the drawn luminance exposure x c(HU) x A")
      ->group("LAO error");
  ranged(c->add_option("--samples", a->error.samples, "voxels --lao-error traces"), {1, 1e7}, true, "2000")
      ->type_name("N")
      ->group("LAO error");
  c->add_option("--seed", a->error.seed, "seed of the --lao-error sample (default 1)")
      ->type_name("N")
      ->group("LAO error");
  setRun(*c, [a] { runInfo(*a); });
}

void addCompute(CLI::App& app) {
  auto a = std::make_shared<ComputeArgs>();
  CLI::App* c = addCommand(
      app, "compute", "compute the LAO incident-light volume (RGB NRRD, opens in 3D Slicer)",
      "<input> -o lao.nrrd",
      "Computes the LAO incident-light volume (RGB: ambient light + gathered emission, Eq. 3-9) "
      "on the CT grid and writes it as a 3-component NRRD that 3D Slicer opens as a vector volume. "
      "By default only the voxels a visible cell reads are traced (the renderer samples no "
      "others); the rest hold 1.0 and the header's lao_traced key says so. --all-voxels traces "
      "every voxel (--lod full).");
  addInputOptions(*c, a->input);
  c->add_option("-o", a->output, "output incident-light volume (.nrrd or .mha); required")
      ->type_name("FILE")
      ->group("output");
  c->add_flag("--all-voxels", a->allVoxels,
              "trace every voxel, also those no visible cell reads (they hold 1.0 otherwise); --lod full")
      ->group("output");
  addLAOOptions(*c, a->lao);
  setRun(*c, [a] { runCompute(*a); });
}

void addRender(CLI::App& app) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* c = addCommand(
      app, "render", "render the CT with LAO shading to a PNG", "<input> -o image.png",
      "Ray casts the CT with the preset's TF; LAO incident light replaces the ambient term (Eq. 2).");
  addInputOptions(*c, a->input);
  c->add_option("-o", a->output, "output PNG; required")->type_name("FILE")->group("output");
  addLAOOptions(*c, a->lao);
  const auto views = names({ViewPreset::Anterior, ViewPreset::Posterior, ViewPreset::Left, ViewPreset::Right,
                            ViewPreset::Superior, ViewPreset::Inferior});
  c->add_option("--view", a->view, "view direction: " + orList(views) + " (default anterior)")
      ->type_name("NAME")
      ->check(oneOf(views))
      ->group("render");
  c->add_option("--fit", a->fit,
                "what the view frames: tissue (default: the voxels the TF shows) or volume (the scanned box)")
      ->type_name("WHAT")
      ->check(oneOf({"tissue", "volume"}))
      ->group("render");
  ranged(c->add_option("--zoom", a->zoom, "magnification after the fit, about its centre"), {0.1, 100.0},
         false, "1")
      ->group("render");
  c->add_option("--size", a->size,
                cat("image size in pixels, W and H in ", kImageSide.text(), " (default ",
                    RenderSettings().width, "x", RenderSettings().height, ")"))
      ->type_name("WxH")
      ->check(validatorOf(parseSize))
      ->group("render");
  c->add_option("--lao", a->light,
                "use a precomputed incident-light volume instead of computing it (--lod full)")
      ->type_name("FILE")
      ->group("render");
  c->add_option("--background", a->background, "background color, each component in [0, 1] (default 0,0,0)")
      ->type_name("R,G,B")
      ->check(validatorOf(parseColor))
      ->group("render");
  addFieldOptions(*c, FieldGroup::Render, a->lao.fields); // shading, step, exposure, light read...
  c->add_option(
       "--renderer", a->renderer,
       "own (default): the project's ray caster, on the engine --backend picks; vtk: VTK's GPU ray caster "
       "(the mapper of 3D Slicer's 3D view) with LAO shading, offscreen: needs an X server (exit 2 without "
       "one); vtk-shade: VTK's own gradient shading of the CT without LAO (3D Slicer's default look)")
      ->type_name("own|vtk|vtk-shade")
      ->check(oneOf({"own", "vtk", "vtk-shade"}))
      ->group("render");
  setRun(*c, [a] { runRender(*a); });
}

void addPresets(CLI::App& app) {
  auto a = std::make_shared<PresetsArgs>();
  CLI::App* c = addCommand(app, "presets", "list the presets (built-in and 3D Slicer's)", "",
                           "Lists the built-in LAO presets and 3D Slicer's presets.");
  c->add_option("--slicer-presets", a->slicerPresets, "3D Slicer presets.xml to list")
      ->type_name("FILE")
      ->group("input");
  setRun(*c, [a] { runPresets(*a); });
}

void addPhantom(CLI::App& app) {
  auto a = std::make_shared<PhantomArgs>();
  CLI::App* c = addCommand(
      app, "phantom", "write a synthetic head-like CT (for machines without data)", "-o phantom.nrrd",
      "Writes a synthetic head-like CT in HU (skull shell with orbits, soft tissue, a cavity). .nrrd (raw) "
      "and .mha are written slab by slab, so volumes larger than memory can be made.");
  c->add_option("-o", a->output,
                "output volume (.nrrd and .mha uncompressed, slab by slab; .nii, .nii.gz whole); required")
      ->type_name("FILE")
      ->group("output");
  c->add_option(
       "--size", a->size,
       cat("voxels per side, or along each axis (1024x1024x600: a slab of the head, the same spacing); ",
           kPhantomSide.text(), " (default ", a->size, ")"))
      ->type_name("N|WxHxD")
      ->group("output");
  setRun(*c, [a] { runPhantom(*a); });
}

void addConvert(CLI::App& app) {
  auto a = std::make_shared<ConvertArgs>();
  CLI::App* c = addCommand(
      app, "convert", "write the CT as a volume file (a DICOM series to NRRD, say)", "<input> -o ct.nrrd",
      "Reads a DICOM series (HU, LPS geometry, as every command reads it) or a volume file and writes it as "
      "int16 .nrrd or .mha (uncompressed), .nii or .nii.gz: the form other tools read, e.g. ParaView's LAO "
      "Light "
      "filter, which reads a raw NRRD piece by piece on each MPI rank.");
  addInputOptions(*c, a->input);
  c->add_option("-o", a->output, "output volume (.nrrd, .mha, .nii or .nii.gz); required")
      ->type_name("FILE")
      ->group("output");
  setRun(*c, [a] { runConvert(*a); });
}

void addCompare(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* c =
      addCommand(app, "compare", "PSNR and largest difference of two images", "A.png B.png",
                 "Prints the PSNR (dB, peak 255) and the largest channel difference of two images of the "
                 "same size, e.g. --renderer vtk against the own renderer.");
  c->add_option("images", a->images, "the two PNG images")->group("arguments");
  setRun(*c, [a] { runCompare(*a); });
}
} // namespace

void addCommands(CLI::App& app) {
  addInfo(app);
  addCompute(app);
  addRender(app);
  addPresets(app);
  addPhantom(app);
  addConvert(app);
  addCompare(app);
}

} // namespace lao::cli
