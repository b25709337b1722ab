// Multiresolution vs full resolution on a real CT (issue benchmark, not a test), side by side in one run:
// for each preset and budget (fraction of the full 16^3 size), LOD selection time, data reduction, LAO time
// (packed, fast method) against the full-resolution reference, render time per frame (512x512) of both
// (the packed renderer's caches are built once per LAO update and not counted), the light
// difference |dA| on the CT grid and the PSNR of the packed render against the full-resolution one; each
// budget without and with the light LOD (PackedLAO.h) at the contrasts given.
// Then the progressive update an interactive caller sees after a TF change (auto LOD under the CLI's
// default 256 MiB budget, 42 directions, one direction per call): time to the first direction (setup
// included), to the first LAO-shaded frame (renderer caches and one frame) and to all 42, packed fast
// method beside the full-resolution reference. Each runs twice: the
// first TF change of the process, and a later one (buffers the OS has handed out before are cheap again).
// Usage: lao-bench-multires [--input DIR|FILE] [--presets a,b] [--budgets 1,0.25,0.1] [--size N]
//                           [--light-lod off,0.7] [--progressive-presets a,b]   (none: skip that part)
//                           [--reps N]   (LAO timings: the fastest of N interleaved runs, default 3)
#include "LAOCore/ImageMetrics.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/PackedLAO.h"
#include "LAOCore/Renderer.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

using namespace lao;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string x; std::getline(in, x, ',');) out.push_back(x);
  return out;
}

struct Options {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001",
              presets = "ct-bone,ct-soft-tissue", budgets = "1,0.25,0.1", progressive = "ct-bone",
              lights = "off,0.7";
  int size = 512, reps = 3;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      o.input = v;
    else if (a == "--presets")
      o.presets = v == "none" ? "" : v;
    else if (a == "--budgets")
      o.budgets = v;
    else if (a == "--progressive-presets")
      o.progressive = v == "none" ? "" : v;
    else if (a == "--size")
      o.size = std::stoi(v);
    else if (a == "--light-lod")
      o.lights = v;
    else if (a == "--reps")
      o.reps = std::max(1, std::stoi(v));
    else {
      std::fprintf(stderr, "lao-bench-multires: unknown option %s\n", a.c_str());
      return false;
    }
  }
  return true;
}

// One budget and light-LOD setting of a preset: its selection, packing (shared by the light settings of one
// budget) and fastest LAO time.
struct Config {
  std::string budget, light;
  LODSelection sel;
  std::shared_ptr<const PackedVolume> pv;
  double lodTime = 0.0, lao = 1e30;
  LightLOD lightLOD() const { return LightLOD{light == "off" ? -1.0 : std::stod(light)}; }
};

std::vector<Config> configsOf(const BlockPyramid& pyramid, const Preset& p, const Options& o) {
  const std::size_t fullBytes = selectLOD(pyramid, p.volumeProperty, p.lao, {}).fullBytes;
  std::vector<Config> configs;
  for (const std::string& b : split(o.budgets)) {
    LODSettings st;
    st.budgetBytes = static_cast<std::size_t>(std::stod(b) * fullBytes);
    const auto t0 = std::chrono::steady_clock::now();
    const LODSelection sel = selectLOD(pyramid, p.volumeProperty, p.lao, st);
    const auto pv = std::make_shared<const PackedVolume>(pyramid, sel.level);
    const double lodTime = since(t0);
    for (const std::string& l : split(o.lights)) configs.push_back({b, l, sel, pv, lodTime});
  }
  return configs;
}

// Mean |dA| over the voxels the reference computed (the others hold 1 in both by construction).
double meanLightError(const LightVolume& light, const LightVolume& ref) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t i = 0; i < light.voxels.size(); ++i)
    if (ref.voxels[i] != glm::vec3(1.0f)) {
      sum += std::abs(light.voxels[i].x - ref.voxels[i].x);
      ++n;
    }
  return n ? sum / n : 0.0;
}

// The table of a preset: each budget and light setting against the full-resolution reference.
void presetRows(const Volume& ct, const BlockPyramid& pyramid, const std::string& name, const Options& o) {
  const Preset p = findPreset(name);
  RenderSettings rs;
  rs.width = rs.height = o.size;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, ct.geometry, Projection::Orthographic);
  std::vector<Config> configs = configsOf(pyramid, p, o);
  // Each path keeps its fastest of `reps` runs (the VM's speed drifts by tens of percent within a minute,
  // and the first run of a process pays its first-touch page faults): the reference's runs back to back,
  // then the packed configurations' runs interleaved. A slowdown after the reference counts against
  // the packed path.
  double laoFull = 1e30;
  for (int r = 0; r < o.reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    LAOReference(ct, p.volumeProperty, p.lao).computeAll();
    laoFull = std::min(laoFull, since(t0));
  }
  for (int r = 0; r < o.reps; ++r)
    for (Config& c : configs) {
      const auto t0 = std::chrono::steady_clock::now();
      PackedLAO(*c.pv, p.volumeProperty, p.lao, PackedLAOMethod::Fast, c.lightLOD()).computeAll();
      c.lao = std::min(c.lao, since(t0));
    }
  LAOReference ref(ct, p.volumeProperty, p.lao);
  ref.computeAll();
  auto t0 = std::chrono::steady_clock::now();
  const RGBImage full = renderVolume(ct, p.volumeProperty, p.lao, &ref.result(), cam, rs);
  const double renderFull = since(t0);
  for (const Config& c : configs) {
    PackedLAO lao(*c.pv, p.volumeProperty, p.lao, PackedLAOMethod::Fast, c.lightLOD());
    lao.computeAll();
    const PackedRenderer renderer(*c.pv, p.volumeProperty, p.lao, &lao); // caches: once per LAO update
    t0 = std::chrono::steady_clock::now();
    const RGBImage img = renderer.render(cam, rs);
    const double renderPackedTime = since(t0);
    std::printf("%-15s %6.0f%% %6s %8.2fx %8.3f %10.2e %8.2fs %8.2fs %7.2fx %8.2fs %8.2fs %7.2fx %9.4f "
                "%9.2f %9zu\n",
                name.c_str(), 100.0 * std::stod(c.budget), c.light.c_str(), c.sel.reduction, c.lodTime,
                c.sel.error, laoFull, c.lao, laoFull / c.lao, renderFull, renderPackedTime,
                renderFull / renderPackedTime, meanLightError(lao.toLightVolume(), ref.result()),
                psnr(full, img), lao.texelCount());
    std::fflush(stdout);
  }
}

// The progressive update after a TF change: setup, first direction, first image, all directions.
void progressiveRows(const Volume& ct, const BlockPyramid& pyramid, const std::string& name,
                     const Options& o) {
  Preset p = findPreset(name);
  RenderSettings rs;
  rs.width = rs.height = o.size;
  rs.shading = Shading::LAO;
  const Camera cam = Camera::fromView(ViewPreset::Anterior, ct.geometry, Projection::Orthographic);
  p.lao.rayFamily = RayFamily::IcosahedronVertices;
  p.lao.subdivision = 1;
  LODSettings st;
  st.budgetBytes = std::size_t(256) << 20;
  for (const double contrast : {-1.0, 0.7})
    for (const char* change : {"first", "later"}) {
      auto t0 = std::chrono::steady_clock::now();
      const LODSelection sel = selectLOD(pyramid, p.volumeProperty, p.lao, st);
      const PackedVolume pv(pyramid, sel.level);
      PackedLAO lao(pv, p.volumeProperty, p.lao, PackedLAOMethod::Fast, LightLOD{contrast});
      const double setup = since(t0);
      lao.addDirections(1);
      const double first = since(t0);
      PackedRenderer renderer(pv, p.volumeProperty, p.lao, &lao); // then updateLight() per step
      renderer.render(cam, rs);
      const double image = since(t0);
      while (lao.directionsDone() < lao.directionCount()) lao.addDirections(1);
      std::printf("%-15s %-24s %-6s %8.3fs %10.3fs %12.3fs %8.2fs %9zu\n", name.c_str(),
                  contrast < 0 ? "packed fast, auto LOD" : "+ light LOD 0.7", change, setup, first, image,
                  since(t0), lao.texelCount());
      std::fflush(stdout);
    }
  for (const char* change : {"first", "later"}) {
    auto t0 = std::chrono::steady_clock::now();
    LAOReference ref(ct, p.volumeProperty, p.lao);
    const double setup = since(t0);
    ref.addDirections(1);
    const double first = since(t0);
    renderVolume(ct, p.volumeProperty, p.lao, &ref.result(), cam, rs);
    const double image = since(t0);
    while (ref.directionsDone() < ref.directionCount()) ref.addDirections(1);
    std::printf("%-15s %-24s %-6s %8.3fs %10.3fs %12.3fs %8.2fs %9s\n", name.c_str(), "reference, full res",
                change, setup, first, image, since(t0), "-");
    std::fflush(stdout);
  }
}
} // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) return 2;
  try {
    const Volume ct = readVolume(o.input).volume;
    auto t0 = std::chrono::steady_clock::now();
    const BlockPyramid pyramid(ct);
    std::printf("input %s: %dx%dx%d; block pyramid built in %.2f s (once per volume)\n", o.input.c_str(),
                ct.dims().x, ct.dims().y, ct.dims().z, since(t0));
    std::printf("%-15s %7s %6s %9s %8s %10s %9s %9s %8s %9s %9s %8s %9s %9s %9s\n", "preset", "budget",
                "light", "reduction", "lod_s", "tf_error", "lao_full", "lao_pack", "lao_x", "rend_full",
                "rend_pack", "rend_x", "mean|dA|", "PSNR_dB", "points");
    for (const std::string& name : split(o.presets)) presetRows(ct, pyramid, name, o);
    std::printf(
        "\nprogressive update after a TF change: auto LOD, 256 MiB budget, 42 directions, one per call\n");
    std::printf("%-15s %-24s %-6s %9s %11s %13s %9s %9s\n", "preset", "path", "change", "setup_s",
                "first_dir_s", "first_image_s", "all_s", "points");
    for (const std::string& name : split(o.progressive)) progressiveRows(ct, pyramid, name, o);
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-multires: %s\n", e.what());
    return 1;
  }
  return 0;
}
