// CPU LAO reference throughput on a real CT (issue benchmark, not a test): voxels/s and ray samples/s
// for 18 and 42 directions, and the scaling from 1 thread to all cores, all in one process so the
// ratios are comparable. Usage:
//   lao-bench-cpu [--input DIR|FILE] [--presets A,B] [--radius MM] [--slices N] [--threads-max N]
// --slices N uses the N central slices (a slab keeps the run short). Times include the per-volume setup
// (padded copy, visibility mask, output allocation); samples/s counts samples inside the volume.
#include "LAOCore/Classification.h"
#include "LAOCore/LAOReference.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <thread>

using namespace lao;

namespace {
Volume centralSlab(const Volume& v, int slices) {
  const glm::ivec3 d = v.dims();
  if (slices <= 0 || slices >= d.z) return v;
  const int k0 = (d.z - slices) / 2;
  Geometry g = v.geometry;
  g.dims.z = slices;
  g.origin = v.geometry.indexToPhysical(glm::dvec3(0, 0, k0));
  Volume out(g);
  const std::size_t plane = static_cast<std::size_t>(d.x) * d.y;
  std::copy(v.voxels.begin() + k0 * plane, v.voxels.begin() + (k0 + slices) * plane, out.voxels.begin());
  return out;
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001",
              presets = "ct-bone,ct-soft-tissue";
  double radius = 10.0;
  int slices = 0; // 0: the whole volume
  unsigned maxThreads = std::thread::hardware_concurrency();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--input")
      input = v;
    else if (a == "--presets")
      presets = v;
    else if (a == "--radius")
      radius = std::stod(v);
    else if (a == "--slices")
      slices = std::stoi(v);
    else if (a == "--threads-max")
      maxThreads = static_cast<unsigned>(std::stoi(v));
    else {
      std::fprintf(stderr, "lao-bench-cpu: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  try {
    const LoadedVolume loaded = readVolume(input);
    const Volume ct = centralSlab(loaded.volume, slices);
    const glm::ivec3 d = ct.dims();
    std::printf("input %s: %dx%dx%d voxels, spacing %.3f x %.3f x %.3f mm, R = %.1f mm\n", input.c_str(), d.x,
                d.y, d.z, ct.geometry.spacing.x, ct.geometry.spacing.y, ct.geometry.spacing.z, radius);
    std::printf("%-15s %-22s %7s %8s %10s %12s %12s %8s\n", "preset", "directions", "threads", "time_s",
                "voxels/s", "samples", "samples/s", "speedup");
    std::stringstream list(presets);
    for (std::string preset; std::getline(list, preset, ',');) {
      Preset p = findPreset(preset);
      p.lao.radius = radius;
      for (const auto& [family, level] :
           {std::pair{RayFamily::OctahedronVertices, 1}, {RayFamily::IcosahedronVertices, 1}}) {
        p.lao.rayFamily = family;
        p.lao.subdivision = level;
        double t1 = 0.0;
        for (unsigned threads = 1; threads <= maxThreads; threads *= 2) {
          const auto t0 = std::chrono::steady_clock::now();
          LAOReference lao(ct, p.volumeProperty, p.lao);
          LAOComputeOptions o;
          o.threads = threads;
          lao.computeAll(o);
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (threads == 1) t1 = s;
          std::printf("%-15s %-18s %3d %7u %8.2f %10.3g %12.4g %12.4g %7.2fx\n", preset.c_str(),
                      toString(family), lao.directionCount(), threads, s,
                      static_cast<double>(ct.voxels.size()) / s, lao.raySamples(), lao.raySamples() / s,
                      t1 / s);
          std::fflush(stdout);
        }
      }
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "lao-bench-cpu: %s\n", e.what());
    return 1;
  }
  return 0;
}
