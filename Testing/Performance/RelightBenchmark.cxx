// Re-lighting a region against a full restart (issue benchmark, not a test), pancreas CT, CPU or GL: for a
// clip plane moved by 1, 5 and 20 mm (axial and sagittal) and a TF ramp narrowed by 50 HU, the time to the
// complete light of the new state, the points traced and the ratio. The full restart of each row is a fresh
// pass of the new state (what the pipeline does when it cannot re-light: a new pass, all directions); one
// per plane axis, at the 5 mm move (the pass costs the same within a few % for the other moves).
//   build/Testing/Performance/lao-bench-relight [--input DIR] [--presets a,b] [--lod full,auto]
//                                                [--slice-subdivision N] [--engine cpu|gl]
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

using namespace lao;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream list(s);
  for (std::string item; std::getline(list, item, ',');) out.push_back(item);
  return out;
}

struct Config {
  std::shared_ptr<const Volume> ct;
  Preset preset;
  LODMode mode;
  Engine engine = Engine::CPU;
};

void setUp(Pipeline& p, const Config& c, const VolumeProperty& vp, const LAOParameters& lao) {
  LODOptions lod;
  lod.mode = c.mode;
  p.setEngine(c.engine);
  p.setLOD(lod);
  p.setVolume(c.ct);
  p.setVolumeProperty(vp);
  p.setParameters(lao);
}

// Seconds to the complete light of (vp, lao) on a new pass (volume set and prepared beforehand).
double fullPass(const Config& c, const VolumeProperty& vp, const LAOParameters& lao, std::size_t* points) {
  Pipeline p;
  setUp(p, c, vp, lao);
  p.prepare();
  const auto t0 = std::chrono::steady_clock::now();
  p.computeAll();
  *points = p.pointsTraced();
  return since(t0);
}

struct Move {
  std::string what;
  VolumeProperty vp;
  LAOParameters lao, from; // the state after and before
  int fullRow;             // the row whose full restart this one compares with
};

// From a cut through the volume's centre (axial: keeps the superior part; sagittal: the left), the moves;
// the TF edit with the axial cut in place.
std::vector<Move> moves(const Config& c) {
  const Geometry& g = c.ct->geometry;
  const glm::dvec3 centre = g.indexToPhysical(0.5 * glm::dvec3(g.dims - 1));
  std::vector<Move> out;
  for (int axis : {2, 0}) {
    glm::dvec3 n(0.0);
    n[axis] = 1.0;
    for (double mm : {1.0, 5.0, 20.0}) {
      Move m{std::string(axis == 2 ? "axial " : "sagittal ") + std::to_string(static_cast<int>(mm)) + " mm",
             c.preset.volumeProperty, c.preset.lao, c.preset.lao, axis == 2 ? 1 : 4};
      m.from.clipPlanes = {{centre, n}};
      m.lao.clipPlanes = {{centre + mm * n, n}};
      out.push_back(m);
    }
  }
  Move tf{"TF ramp -50 HU", c.preset.volumeProperty, c.preset.lao, c.preset.lao, 6};
  auto& pts = tf.vp.scalarOpacity.points; // the first rising point moves up by 50 HU: a narrower ramp
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].y > pts[i - 1].y) {
      pts[i - 1].x = std::min(pts[i - 1].x + 50.0, pts[i].x - 1.0);
      break;
    }
  tf.lao.clipPlanes = tf.from.clipPlanes = {{centre, {0, 0, 1}}};
  out.push_back(tf);
  return out;
}

void run(const Config& c, const std::string& presetName) {
  const std::vector<Move> ms = moves(c);
  std::vector<double> full(ms.size(), 0.0);
  std::vector<std::size_t> fullPoints(ms.size(), 0);
  for (std::size_t i = 0; i < ms.size(); ++i)
    if (static_cast<int>(i) == ms[i].fullRow) full[i] = fullPass(c, ms[i].vp, ms[i].lao, &fullPoints[i]);
  for (const Move& m : ms) {
    Pipeline p;
    setUp(p, c, c.preset.volumeProperty, m.from);
    p.computeAll();
    const PipelineCounters c0 = p.counters();
    const auto t0 = std::chrono::steady_clock::now();
    p.setVolumeProperty(m.vp);
    p.setParameters(m.lao);
    p.computeAll();
    const double t = since(t0);
    const PipelineCounters c1 = p.counters();
    const bool region = c1.regionUpdates > c0.regionUpdates;
    const std::size_t points =
        region ? static_cast<std::size_t>(c1.regionPoints - c0.regionPoints) : p.pointsTraced();
    const double f = full[static_cast<std::size_t>(m.fullRow)];
    const std::string how = region ? "region"
                            : c1.regionRestarts > c0.regionRestarts
                                ? "restart: " + p.regionRestartReason()
                                : std::string("restart: the LOD selection reads the main TF");
    std::printf("%-16s %-5s %-16s %10.2f %10.2f %8.1fx %12zu %12zu  %s\n", presetName.c_str(),
                c.mode == LODMode::Auto ? "auto" : "full", m.what.c_str(), f, t, f / t,
                fullPoints[static_cast<std::size_t>(m.fullRow)], points, how.c_str());
    std::fflush(stdout);
  }
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001",
              presets = "ct-bone,ct-soft-tissue", lods = "full,auto";
  int subdivision = 0;
  Engine engine = Engine::CPU;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--presets")
      presets = v;
    else if (a == "--lod")
      lods = v;
    else if (a == "--slice-subdivision")
      subdivision = std::stoi(v);
    else if (a == "--engine")
      engine = parseEngine(v);
  }
  try {
    ReadOptions ro;
    ro.sliceSubdivision = subdivision;
    const auto ct = std::make_shared<const Volume>(readVolume(input, ro).volume);
    std::printf("input %s: %dx%dx%d, %s engine\n", input.c_str(), ct->geometry.dims.x, ct->geometry.dims.y,
                ct->geometry.dims.z, toString(engine));
    std::printf("%-16s %-5s %-16s %10s %10s %9s %12s %12s\n", "preset", "LOD", "edit", "full_s", "region_s",
                "ratio", "full_points", "points");
    for (const std::string& name : split(presets))
      for (const std::string& lod : split(lods)) {
        Preset preset = findPreset(name);
        run({ct, preset, lod == "auto" ? LODMode::Auto : LODMode::Full, engine}, name);
      }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lao-bench-relight: %s\n", e.what());
    return 1;
  }
  return 0;
}
