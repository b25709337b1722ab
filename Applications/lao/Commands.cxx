#include "Commands.h"

#include "Classification.h"
#include "CliSupport.h"
#include "CommandLine.h"
#include "DicomSeriesReader.h"
#include "Error.h"
#include "ImageMetrics.h"
#include "LAOReference.h"
#include "PackedLAO.h"
#include "Phantom.h"
#include "Pipeline.h"
#include "Presets.h"
#include "Renderer.h"
#include "VolumeIO.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace fs = std::filesystem;

namespace lao::cli {

namespace {
const std::vector<OptionSpec> kInputOptions = {
    {"--series", "UID", "DICOM series to read (default: the CT series with most slices)"},
    {"--resample", "",
     "resample tilted or irregularly spaced series onto a regular grid instead of refusing"},
    {"--max-memory", "MB", "refuse volumes larger than this (default 4096)"},
};
const std::vector<OptionSpec> kLAOOptions = {
    {"--preset", "NAME|FILE",
     "preset: built-in name, 3D Slicer preset name (CT-AAA...), .json or .vp (default ct-bone)"},
    {"--params", "FILE", "JSON parameter file; its sections override the preset's"},
    {"--slicer-presets", "FILE", "3D Slicer presets.xml to look preset names up in"},
    {"--radius", "MM", "LAO sphere radius R in mm"},
    {"--offset", "MM", "LAO ray start offset a in mm"},
    {"--rays", "FAMILY[:LEVEL]",
     "ray directions, e.g. octahedron-vertices:1 (18 rays), icosahedron-vertices:1 (42)"},
    {"--clip", "SPEC",
     "clip plane: 'ox,oy,oz,nx,ny,nz' (LPS mm, keeps the side the normal points to) or "
     "'SIDE:FRACTION' removing that fraction of the volume from SIDE "
     "(anterior, posterior, left, right, superior, inferior)",
     true},
    {"--clip-mode", "MODE", "cropped (removed tissue casts no shadow) or context (it still does)"},
    {"--lod", "auto|full",
     "multiresolution: auto picks block levels under --budget from the TF (default full)"},
    {"--budget", "MB",
     "memory for the packed CT + LAO atlases with --lod auto (default 256); implies --lod auto"},
    {"--light-lod", "CONTRAST|off",
     "with --lod auto: light on every second voxel, interpolated, in 16^3 blocks whose LAO opacity varies "
     "by at most CONTRAST in 0..1 (0.7: 1.3-3.9x fewer rays, 41-46 dB on the pancreas CT; default off)"},
    {"--backend", "gl|cpu|auto",
     "LAO engine: gl (headless OpenGL 4.3), cpu, or auto: gl when the capability check "
     "passes, else cpu (default auto; --lod auto runs on the cpu)"},
    {"--progressive", "N", "stop after the first N ray directions (Eq. 9: a usable partial result)"},
    {"--verbose", "", "timing lines for each stage"},
    {"--threads", "N", "worker threads (default: all cores)"},
    {"--help", "", "show this help"},
};

std::vector<OptionSpec> join(std::initializer_list<const std::vector<OptionSpec>*> lists,
                             std::vector<OptionSpec> extra = {}) {
  std::vector<OptionSpec> all = std::move(extra);
  for (const auto* l : lists) all.insert(all.end(), l->begin(), l->end());
  return all;
}

ReadOptions readOptions(const ParsedArgs& a) {
  ReadOptions o;
  o.seriesUid = a.get("--series", "");
  o.resample = a.has("--resample");
  if (a.has("--max-memory"))
    o.maxBytes =
        static_cast<std::size_t>(toDouble("--max-memory", a.get("--max-memory"), 1, 1 << 20) * 1024 * 1024);
  return o;
}

LoadedVolume load(const ParsedArgs& a) {
  if (a.positional.size() != 1)
    throw Error(cat("expected exactly one input (DICOM folder or volume file), got ", a.positional.size()));
  LoadedVolume v = readVolume(a.positional[0], readOptions(a));
  for (const std::string& w : v.warnings) std::cerr << "lao: warning: " << w << "\n";
  return v;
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
}

ClipPlane parseClip(const std::string& spec, const Geometry& g) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) {
    const std::vector<double> v = toDoubles("--clip", spec, 6);
    if (std::hypot(v[3], v[4], v[5]) < 1e-12) throw Error(cat("--clip '", spec, "': the normal is zero"));
    return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  }
  const std::string side = spec.substr(0, colon);
  const double f = toDouble("--clip", spec.substr(colon + 1), 0.0, 1.0);
  // Bounding box in LPS; the side names an axis direction (LPS: +x left, +y posterior, +z superior).
  glm::dvec3 lo(1e300), hi(-1e300);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p = g.indexToPhysical(
        glm::dvec3((c & 1) ? g.dims.x - 1 : 0, (c & 2) ? g.dims.y - 1 : 0, (c & 4) ? g.dims.z - 1 : 0));
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  int axis;
  double sign;
  if (side == "left")
    axis = 0, sign = 1;
  else if (side == "right")
    axis = 0, sign = -1;
  else if (side == "posterior")
    axis = 1, sign = 1;
  else if (side == "anterior")
    axis = 1, sign = -1;
  else if (side == "superior")
    axis = 2, sign = 1;
  else if (side == "inferior")
    axis = 2, sign = -1;
  else
    throw Error(cat("--clip '", spec, "': side '", side,
                    "' is not anterior, posterior, left, right, superior or inferior"));
  ClipPlane c;
  c.origin = 0.5 * (lo + hi);
  c.origin[axis] = sign > 0 ? hi[axis] - f * (hi[axis] - lo[axis]) : lo[axis] + f * (hi[axis] - lo[axis]);
  c.normal = glm::dvec3(0.0);
  c.normal[axis] = -sign; // keep the part away from the removed side
  return c;
}

Setup setup(const ParsedArgs& a, const Geometry& g) {
  Setup s;
  PresetSearch search;
  search.slicerPresetsXml = a.get("--slicer-presets", "");
  s.preset = findPreset(a.get("--preset", "ct-bone"), search);
  if (a.has("--params")) {
    const Preset p = readPresetJson(a.get("--params"));
    if (p.hasVolumeProperty) s.preset.volumeProperty = p.volumeProperty;
    if (p.hasLao) s.preset.lao = p.lao;
  }
  LAOParameters& l = s.preset.lao;
  if (a.has("--radius")) l.radius = toDouble("--radius", a.get("--radius"), 1e-3, 1e4);
  if (a.has("--offset")) l.offset = toDouble("--offset", a.get("--offset"), 0.0, 1e4);
  if (a.has("--rays")) {
    const std::string r = a.get("--rays");
    const auto colon = r.find(':');
    l.rayFamily = parseRayFamily(r.substr(0, colon));
    l.subdivision = colon == std::string::npos ? 0 : toInt("--rays level", r.substr(colon + 1), 0, 4);
  }
  if (a.has("--clip"))
    for (const std::string& c : a.values.at("--clip")) l.clipPlanes.push_back(parseClip(c, g));
  if (a.has("--clip-mode")) l.clipMode = parseClipMode(a.get("--clip-mode"));
  if (a.has("--threads")) s.threads = static_cast<unsigned>(toInt("--threads", a.get("--threads"), 1, 1024));
  const std::string backend = a.get("--backend", "auto");
  if (backend != "gl" && backend != "cpu" && backend != "auto")
    throw Error(cat("--backend '", backend, "': expected gl, cpu or auto"));
  s.engine = parseEngine(backend);
  if (a.has("--progressive")) s.progressive = toInt("--progressive", a.get("--progressive"), 1, 100000);
  s.verbose = a.has("--verbose");
  const std::string lod = a.get("--lod", a.has("--budget") ? "auto" : "full");
  if (lod != "auto" && lod != "full") throw Error(cat("--lod '", lod, "': expected auto or full"));
  s.lod.mode = lod == "auto" ? LODMode::Auto : LODMode::Full;
  if (a.has("--budget") && s.lod.mode != LODMode::Auto) throw Error("--budget needs --lod auto");
  const std::string light = a.get("--light-lod", "off");
  if (light != "off") {
    if (s.lod.mode != LODMode::Auto) throw Error("--light-lod needs --lod auto");
    s.lod.light.contrast = toDouble("--light-lod", light, 0, 1);
    if (s.engine == Engine::GL)
      throw Error("--light-lod runs on the CPU engine only: use --backend cpu or auto, or leave it off");
  }
  s.lod.settings.budgetBytes =
      static_cast<std::size_t>(toDouble("--budget", a.get("--budget", "256"), 1, 1 << 20) * 1024 * 1024);
  l.validate();
  return s;
}

std::string lodSummary(const LODSelection& sel) {
  const auto& h = sel.histogram;
  return cat("LOD: blocks 16^3 ", h[0], ", 8^3 ", h[1], ", 4^3 ", h[2], ", 2^3 ", h[3], ", 1^3 ", h[4],
             ", empty ", h[5], "; ", sel.bytes / 1048576.0, " of ", sel.fullBytes / 1048576.0,
             " MiB (reduction ", sel.reduction, "x), estimated TF error ", sel.error);
}

// The pipeline for one command: the volume, the preset's TFs, the LAO and LOD settings and the engine.
void configure(Pipeline& p, std::shared_ptr<const Volume> ct, const Setup& s) {
  p.setThreads(s.threads);
  p.setEngine(s.engine);
  p.setLOD(s.lod);
  p.setVolume(std::move(ct));
  p.setVolumeProperty(s.preset.volumeProperty);
  p.setParameters(s.preset.lao);
  const auto t0 = std::chrono::steady_clock::now();
  p.prepare();
  if (p.engine() == Engine::CPU && s.engine != Engine::CPU) std::cerr << "lao: " << p.engineReason() << "\n";
  if (s.verbose) std::cerr << "engine: " << p.engineReason() << "\n";
  if (p.lodSelection())
    std::cerr << lodSummary(*p.lodSelection()) << "; selected and packed in " << secondsSince(t0) << " s\n";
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
  std::cerr << cat("LAO (", what, "): ", done.done, " directions over ", p.pointsTraced(), " points",
                   p.raySamples() > 0 ? cat(", ", p.raySamples() / 1e6, " M ray samples") : std::string(),
                   " in ", secondsSince(t0), " s on ", p.renderer(), "\n");
}

bool wantsHelp(const std::vector<std::string>& args) {
  for (const std::string& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}
} // namespace

int runInfo(const std::vector<std::string>& args) {
  const auto specs = join({&kInputOptions, &kLAOOptions});
  if (wantsHelp(args)) {
    std::cout << usage(
        "lao info <input> [options]",
        "Prints the DICOM series found, the volume geometry (LPS), the HU range and the multiresolution\n"
        "level-of-detail histogram and data reduction the preset's TF gives under --budget.",
        specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  if (a.positional.size() == 1 && fs::is_directory(a.positional[0])) {
    const auto series = listDicomSeries(a.positional[0]);
    std::cout << "DICOM series in " << a.positional[0] << ":\n";
    for (const DicomSeriesInfo& s : series)
      std::cout << "  " << s.uid << "  " << s.modality << "  " << s.sliceCount << " slices  " << s.columns
                << "x" << s.rows << "  \"" << s.description << "\"\n";
  }
  const LoadedVolume v = load(a);
  const Geometry& g = v.volume.geometry;
  const HURange r = scalarRange(v.volume);
  std::cout << "source:     " << v.source << "\n";
  if (!v.seriesUid.empty())
    std::cout << "series:     " << v.seriesUid << " (" << v.modality << ") \"" << v.description << "\"\n";
  std::cout << cat("dimensions: ", g.dims.x, " x ", g.dims.y, " x ", g.dims.z, " voxels (",
                   v.volume.voxels.size() * 2 / 1048576.0, " MiB as int16)\n");
  std::cout << cat("spacing:    ", g.spacing.x, " x ", g.spacing.y, " x ", g.spacing.z, " mm\n");
  std::cout << cat("origin:     ", g.origin.x, ", ", g.origin.y, ", ", g.origin.z,
                   " mm (LPS; RAS = ", -g.origin.x, ", ", -g.origin.y, ", ", g.origin.z, ")\n");
  for (int c = 0; c < 3; ++c)
    std::cout << cat(c == 0 ? "direction:  " : "            ", "axis ", "ijk"[c], " = (", g.direction[c].x,
                     ", ", g.direction[c].y, ", ", g.direction[c].z, ") LPS\n");
  std::cout << cat("HU range:   ", r.lo, " .. ", r.hi, "\n");
  Setup s = setup(a, g);
  s.lod.mode = LODMode::Auto; // the summary of what --lod auto would choose
  s.lod.light = {};
  s.engine = Engine::CPU;
  Pipeline p;
  configure(p, std::make_shared<const Volume>(v.volume), s);
  std::cout << cat("preset:     ", s.preset.name, " (", s.preset.source, ")\n");
  std::cout << lodSummary(*p.lodSelection()) << " (budget " << s.lod.settings.budgetBytes / 1048576.0
            << " MiB)\n";
  return 0;
}

int runCompute(const std::vector<std::string>& args) {
  const auto specs =
      join({&kInputOptions, &kLAOOptions}, {{"-o", "FILE", "output incident-light volume (.nrrd or .mha)"}});
  if (wantsHelp(args)) {
    std::cout << usage(
        "lao compute <input> -o lao.nrrd [options]",
        "Computes the LAO incident-light volume (RGB: ambient light + gathered emission, Eq. 3-9)\n"
        "on the CT grid and writes it as a 3-component NRRD that 3D Slicer opens as a vector volume.",
        specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  if (!a.has("-o")) throw Error("compute needs -o FILE for the incident-light volume");
  if (a.positional.size() == 1) refuseOverwritingInput(a.positional[0], a.get("-o"));
  LoadedVolume v = load(a);
  const Setup s = setup(a, v.volume.geometry);
  Pipeline p;
  configure(p, std::make_shared<const Volume>(std::move(v.volume)), s);
  computeLAO(p, s);
  const LightVolume& light = *p.light().light; // on the CT grid (packed: interblock interpolation)
  writeLightVolume(light, a.get("-o"));
  std::cerr << "wrote " << a.get("-o") << "\n";
  return 0;
}

int runRender(const std::vector<std::string>& args) {
  const auto specs =
      join({&kInputOptions, &kLAOOptions},
           {{"-o", "FILE", "output PNG"},
            {"--view", "NAME", "anterior (default), posterior, left, right, superior, inferior"},
            {"--projection", "P", "orthographic (default) or perspective"},
            {"--shading", "MODE", "lao (default), phong, lao+phong or none"},
            {"--size", "WxH", "image size in pixels (default 512x512)"},
            {"--lao", "FILE", "use a precomputed incident-light volume instead of computing it"},
            {"--background", "R,G,B", "background color in [0,1] (default 0,0,0)"},
            {"--step", "F", "sample distance as a fraction of the smallest voxel spacing (default 0.5)"},
            {"--exposure", "X",
             "scale of the LAO incident light (default 2: open flat surfaces show their TF color)"},
            {"--no-emission", "", "do not add the emission TF in the rendering pass"},
            {"--renderer", "own|vtk",
             "own (default): the project's ray caster on the engine --backend picks; vtk: VTK's GPU ray "
             "caster (the mapper of 3D Slicer's 3D view) with LAO shading, offscreen, needs an X server; "
             "draws --shading lao or none"}});
  if (wantsHelp(args)) {
    std::cout << usage(
        "lao render <input> -o image.png [options]",
        "Ray casts the CT with the preset's TF; LAO incident light replaces the ambient term (Eq. 2).",
        specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  if (!a.has("-o")) throw Error("render needs -o FILE for the PNG image");
  if (a.positional.size() == 1) refuseOverwritingInput(a.positional[0], a.get("-o"));
  RenderSettings rs;
  if (a.has("--shading")) rs.shading = parseShading(a.get("--shading"));
  if (a.has("--size")) {
    const std::string sz = a.get("--size");
    const auto x = sz.find('x');
    if (x == std::string::npos) throw Error(cat("--size '", sz, "': expected WxH, e.g. 512x512"));
    rs.width = toInt("--size width", sz.substr(0, x), 1, 16384);
    rs.height = toInt("--size height", sz.substr(x + 1), 1, 16384);
  }
  if (a.has("--background")) {
    const auto b = toDoubles("--background", a.get("--background"), 3);
    rs.background = {b[0], b[1], b[2]};
  }
  if (a.has("--step")) rs.stepFactor = toDouble("--step", a.get("--step"), 0.01, 4.0);
  rs.emission = !a.has("--no-emission");
  if (a.has("--exposure")) rs.exposure = toDouble("--exposure", a.get("--exposure"), 1e-3, 100.0);
  const ViewPreset view = parseViewPreset(a.get("--view", "anterior"));
  const std::string proj = a.get("--projection", "orthographic");
  if (proj != "orthographic" && proj != "perspective")
    throw Error(cat("--projection '", proj, "': expected orthographic or perspective"));
  const std::string rendererName = a.get("--renderer", "own");
  if (rendererName != "own" && rendererName != "vtk")
    throw Error(cat("--renderer '", rendererName, "': expected own or vtk"));
  const bool vtkRenderer = rendererName == "vtk";
  if (vtkRenderer) requireVTKRenderer(); // before any work: no X server is one line and exit 2
  LoadedVolume v = load(a);
  const Setup s = setup(a, v.volume.geometry);
  rs.threads = s.threads;
  rs.validate();
  const bool needLight = rs.shading == Shading::LAO || rs.shading == Shading::LAOPhong;
  const Camera cam = Camera::fromView(
      view, v.volume.geometry, proj == "perspective" ? Projection::Perspective : Projection::Orthographic);
  RenderStats stats;
  RGBImage img;
  const auto t0 = std::chrono::steady_clock::now();
  if (a.has("--lao")) { // a precomputed light: the CPU renderer on the full-resolution CT
    if (s.lod.mode == LODMode::Auto)
      throw Error("--lao (a full-resolution light volume) works with --lod full only");
    const LightVolume light = readLightVolume(a.get("--lao"));
    if (!light.geometry.sameGrid(v.volume.geometry, 1e-4))
      throw Error(cat("--lao '", a.get("--lao"), "' is on another grid than the CT (", light.geometry.dims.x,
                      "x", light.geometry.dims.y, "x", light.geometry.dims.z,
                      "): compute it from the same input"));
    if (vtkRenderer)
      img = renderWithVTK(v.volume, s.preset, needLight ? &light : nullptr, cam, rs);
    else
      img = renderVolume(v.volume, s.preset.volumeProperty, s.preset.lao, needLight ? &light : nullptr, cam,
                         rs, &stats);
  } else {
    Pipeline p;
    configure(p, std::make_shared<const Volume>(v.volume), s);
    if (needLight) computeLAO(p, s);
    if (vtkRenderer) {
      const LightSnapshot light = needLight ? p.light() : LightSnapshot{};
      img = renderWithVTK(v.volume, s.preset, light.light.get(), cam, rs);
    } else {
      img = p.render(cam, rs, &stats);
    }
  }
  const double sec = secondsSince(t0);
  std::cerr << cat("render: ", rs.width, "x", rs.height, " ", toString(rs.shading), ", ", stats.samples / 1e6,
                   " M samples in ", sec, " s\n");
  writePng(img, a.get("-o"));
  std::cerr << "wrote " << a.get("-o") << "\n";
  return 0;
}

int runPresets(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> specs = {{"--slicer-presets", "FILE", "3D Slicer presets.xml to list"},
                                         {"--help", "", "show this help"}};
  if (wantsHelp(args)) {
    std::cout << usage("lao presets [options]", "Lists the built-in LAO presets and 3D Slicer's presets.",
                       specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  PresetSearch search;
  search.slicerPresetsXml = a.get("--slicer-presets", "");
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
    return 0;
  }
  std::vector<std::string> skipped;
  const std::vector<Preset> slicer = readSlicerPresetsXml(xml, &skipped);
  std::cout << "3D Slicer (" << xml << "):\n ";
  for (const Preset& p : slicer) std::cout << " " << p.name;
  std::cout << "\n";
  for (const std::string& s : skipped) std::cout << "  skipped " << s << "\n";
  return 0;
}

} // namespace lao::cli

namespace lao::cli {
int runCompare(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> specs = {{"--help", "", "show this help"}};
  if (wantsHelp(args)) {
    std::cout << usage(
        "lao compare A.png B.png",
        "Prints the PSNR (dB, peak 255) and the largest channel difference of two images of the "
        "same size, e.g. --renderer vtk against the own renderer.",
        specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  if (a.positional.size() != 2) throw Error(cat("compare needs two PNG files, got ", a.positional.size()));
  const RGBImage x = readPng(a.positional[0]), y = readPng(a.positional[1]);
  if (x.width != y.width || x.height != y.height)
    throw Error(cat("'", a.positional[1], "' is ", y.width, "x", y.height, ": expected the size of '",
                    a.positional[0], "', ", x.width, "x", x.height));
  int worst = 0;
  for (std::size_t i = 0; i < x.rgb.size(); ++i) worst = std::max(worst, std::abs(x.rgb[i] - y.rgb[i]));
  std::cout << cat("PSNR ", psnr(x, y), " dB, largest channel difference ", worst, " of 255\n");
  return 0;
}

int runPhantom(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> specs = {{"-o", "FILE", "output volume (.nrrd, .mha, .nii, .nii.gz)"},
                                         {"--size", "N", "voxels per side (default 128)"},
                                         {"--help", "", "show this help"}};
  if (wantsHelp(args)) {
    std::cout << usage(
        "lao phantom -o phantom.nrrd [--size N]",
        "Writes a synthetic head-like CT in HU (skull shell with orbits, soft tissue, a cavity).", specs);
    return 0;
  }
  const ParsedArgs a = parse(args, specs);
  if (!a.has("-o")) throw Error("phantom needs -o FILE");
  if (!a.positional.empty()) throw Error(cat("phantom takes no input, got '", a.positional[0], "'"));
  writeVolume(makeHeadPhantom(toInt("--size", a.get("--size", "128"), 16, 1024)), a.get("-o"));
  std::cerr << "wrote " << a.get("-o") << "\n";
  return 0;
}
} // namespace lao::cli
