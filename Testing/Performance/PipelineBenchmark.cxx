// lao::Pipeline on the pancreas CT (issue benchmark, not a test): how long a running step takes to stop
// after a parameter change from another thread (the UI), per engine path; and the time from a TF change to
// the first direction.
//   build/Testing/Performance/lao-bench-pipeline [--input DIR] [--repeats N] [--presets a,b]
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

using namespace lao;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001",
              presets = "ct-bone,ct-soft-tissue";
  int repeats = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--repeats")
      repeats = std::stoi(v);
    else if (a == "--presets")
      presets = v;
  }
  try {
    const auto ct = std::make_shared<const Volume>(readVolume(input).volume);
    std::printf("input %s: %dx%dx%d, CPU engine, %d cancels per row\n", input.c_str(), ct->geometry.dims.x,
                ct->geometry.dims.y, ct->geometry.dims.z, repeats);
    std::printf("%-16s %-6s %14s %14s %16s\n", "preset", "LOD", "cancel_max_ms", "cancel_mean_ms",
                "first_direction_s");
    std::stringstream list(presets);
    for (std::string name; std::getline(list, name, ',');) {
      Preset preset = findPreset(name);
      preset.lao.rayFamily = RayFamily::IcosahedronVertices; // 42 directions: a run outlasts the 300 ms
      preset.lao.subdivision = 1;
      for (LODMode mode : {LODMode::Full, LODMode::Auto}) {
        Pipeline p;
        LODOptions lod;
        lod.mode = mode;
        lod.settings.budgetBytes = 256u << 20;
        p.setEngine(Engine::CPU);
        p.setLOD(lod);
        p.setVolume(ct);
        p.setVolumeProperty(preset.volumeProperty);
        p.setParameters(preset.lao);
        p.prepare();
        // TF change -> first direction (LOD reselect and plan included with auto LOD).
        VolumeProperty other = preset.volumeProperty;
        // A change inside the ramp (not of the transparent end, which would make air visible).
        other.scalarOpacity.points[other.scalarOpacity.points.size() / 2].y *= 0.9;
        p.setVolumeProperty(other);
        auto t0 = std::chrono::steady_clock::now();
        p.step(0.0);
        const double first = since(t0);
        std::vector<double> ms;
        LAOParameters l = preset.lao;
        for (int r = 0; r < repeats; ++r) {
          p.step(0.0); // the pass of the current state exists: the next step only traces
          std::chrono::steady_clock::time_point changed;
          std::thread ui([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(300));
            l.radius = preset.lao.radius * (r % 2 ? 1.0 : 1.1);
            changed = std::chrono::steady_clock::now();
            p.setParameters(l); // cancels the running step
          });
          const PipelineProgress run = p.step(1e9);
          const auto stopped = std::chrono::steady_clock::now();
          ui.join();
          if (run.cancelled) ms.push_back(1e3 * std::chrono::duration<double>(stopped - changed).count());
        }
        if (ms.empty()) {
          std::printf("%-16s %-6s: every run finished before the change; use a larger ray set\n",
                      name.c_str(), mode == LODMode::Auto ? "auto" : "full");
          continue;
        }
        double mean = 0.0;
        for (double m : ms) mean += m / ms.size();
        std::printf("%-16s %-6s %14.1f %14.1f %16.2f\n", name.c_str(),
                    mode == LODMode::Auto ? "auto" : "full", *std::max_element(ms.begin(), ms.end()), mean,
                    first);
        std::fflush(stdout);
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-pipeline: %s\n", e.what());
    return 1;
  }
  return 0;
}
