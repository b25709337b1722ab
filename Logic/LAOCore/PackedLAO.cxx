#include "LAOCore/PackedLAO.h"

#include "LAOCore/Classification.h"
#include "LAOCore/PackedLAOPlan.h"
#include "LAOCore/Parallel.h"
#include "LAOCore/RendererCore.h"

#include <algorithm>
#include <cmath>
#include <thread>

namespace lao {

using namespace multires;

PackedLAO::~PackedLAO() = default;

PackedLAO::PackedLAO(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& p,
                     PackedLAOMethod method, LightLOD lightLOD)
    : pv_(pv), setup_(pv, vp, p), method_(method), vp_(vp), lightLOD_(lightLOD) {
  const std::size_t atlasTexels = pv.atlas().size();
  assignLarge(atlasLight_, atlasTexels, glm::vec3(1.0f));
  blockLight_.assign(pv.pyramid().blockCount(), glm::vec3(1.0f));
  if (method == PackedLAOMethod::Exact) {
    // Work items: every used atlas texel, then the centre of every block that is not in the atlas.
    const glm::ivec3 a = pv.atlasSize();
    for (int z = 0; z < a.z; ++z)
      for (int y = 0; y < a.y; ++y)
        for (int x = 0; x < a.x; ++x) {
          glm::vec3 v;
          int b;
          if (pv.texelPosition({x, y, z}, &v, &b))
            items_.push_back({v, (static_cast<std::size_t>(z) * a.y + y) * a.x + x});
        }
    for (int b = 0; b < pv.pyramid().blockCount(); ++b)
      if (pv.level(b) == kEmptyLevel)
        items_.push_back({glm::vec3(pv.pyramid().blockCoord(b) * kBlockSize) + 7.5f, atlasTexels + b});
  }
  points_ = items_.size();
  if (method != PackedLAOMethod::Fast) return;
  PackedLAOPlan plan = planPackedLAO(pv, vp, setup_, lightLOD);
  runSlots_ = std::move(plan.segments);
  coarse_ = std::move(plan.coarse);
  gridLight_.assign(plan.gridPoints, glm::vec3(1.0f));
  engine_ = std::make_unique<LAOReference>(std::move(plan.field), setup_, std::move(plan.runs));
  points_ = engine_->pointLight().size();
}

glm::vec3 PackedLAO::directionalLight(const glm::vec3& texel, int k, long* count) const {
  const LAOSetup& su = setup_;
  const Geometry& g = su.geometry;
  // A removed texel takes the light of its projection onto the cut (as the fast method and the reference).
  const glm::vec3 x = su.clipIndex.empty() ? texel : projectToKept(su.clipIndex, texel);
  const glm::vec3 dir(su.indexDirection(k)); // index units per mm
  // The ray stays inside the volume and the kept half-spaces until tExit (convex region).
  float tExit = static_cast<float>(su.radius);
  for (int a = 0; a < 3; ++a) {
    if (dir[a] > 0.0f)
      tExit = std::min(tExit, (g.dims[a] - 1 - x[a]) / dir[a]);
    else if (dir[a] < 0.0f)
      tExit = std::min(tExit, -x[a] / dir[a]);
  }
  for (const glm::vec4& c : su.clipIndex) {
    const float at0 = glm::dot(glm::vec3(c), x) + c.w, dn = glm::dot(glm::vec3(c), dir);
    if (dn < 0.0f) tExit = std::min(tExit, -at0 / dn);
  }
  thread_local std::vector<AdaptiveSample> samples;
  const float a = static_cast<float>(su.offset), R = static_cast<float>(su.radius);
  adaptiveSamples(pv_, x, dir, a, static_cast<float>(su.step), su.steps, &samples);
  const float inv = 1.0f / (R - a), invUnit = static_cast<float>(1.0 / su.unit);
  const std::vector<float>& tau = su.tau;
  const std::vector<glm::vec3>& emis = su.emission;
  float T = 1.0f, ambient = 0.0f, lsum = 0.0f;
  glm::vec3 emission(0.0f);
  long n = 0;
  for (const AdaptiveSample& s : samples) {
    if (s.t > tExit + 1e-4f) break; // the rest of the ray runs through empty space
    ++n;
    const float t = pv_.sample(x + s.t * dir) - static_cast<float>(su.range.lo);
    const int e = std::clamp(static_cast<int>(t), 0, static_cast<int>(tau.size()) - 2);
    const float f = std::clamp(t - e, 0.0f, 1.0f);
    const float depth = tau[e] + f * (tau[e + 1] - tau[e]);
    const float l = (s.before + s.after) * inv;
    T *= std::exp(-depth * s.before * invUnit); // Eq. 6, extent s_i split at the sample (see LAOReference)
    ambient += l * T;
    emission += (l * T) * (emis[e] + f * (emis[e + 1] - emis[e]));
    lsum += l;
    T *= std::exp(-depth * s.after * invUnit);
    if (T < 1e-6f) break;
  }
  if (count) *count += n;
  return glm::vec3(ambient + T * std::max(0.0f, 1.0f - lsum)) + emission;
}

bool PackedLAO::addDirections(int n, const LAOComputeOptions& opt) {
  n = std::clamp(n, 0, directionCount() - done_);
  if (n == 0) return true;
  if (method_ == PackedLAOMethod::Fast) { // the engine keeps Eq. 9; copy its points to their texels
    const double before = engine_->raySamples();
    if (!engine_->addDirections(n, opt)) return false;
    copyEngineLight();
    history_.emplace_back(done_, n);
    ++lightVersion_;
    done_ += n;
    samples_ += engine_->raySamples() - before;
    // Complete: nothing reads the engine again, and its field is the CT grid at 2 B a voxel.
    if (done_ == directionCount()) engine_.reset();
    return true;
  }
  const int k0 = done_, k1 = done_ + n;
  std::vector<glm::vec3> scratch(items_.size(), glm::vec3(0.0f));
  std::atomic<long> chunksDone{0}, samples{0};
  constexpr long kChunk = 256;
  const long chunks = (static_cast<long>(items_.size()) + kChunk - 1) / kChunk;
  const std::thread::id caller = std::this_thread::get_id();
  parallelFor(chunks, opt.threads ? opt.threads : defaultThreadCount(), opt.cancel, [&](long c) {
    long local = 0;
    const std::size_t e = std::min(items_.size(), static_cast<std::size_t>((c + 1) * kChunk));
    for (std::size_t i = static_cast<std::size_t>(c * kChunk); i < e; ++i)
      for (int q = 0; q < n; ++q)
        scratch[i] +=
            static_cast<float>(setup_.weights[k0 + q]) * directionalLight(items_[i].voxel, k0 + q, &local);
    samples += local;
    const long d = ++chunksDone;
    if (opt.progress && std::this_thread::get_id() == caller) opt.progress(static_cast<double>(d) / chunks);
  });
  if (opt.cancel && opt.cancel->load()) return false;
  const float keep = static_cast<float>(k0) / k1, add = 1.0f / k1;
  const std::size_t atlasTexels = atlasLight_.size();
  for (std::size_t i = 0; i < items_.size(); ++i) {
    glm::vec3& out = items_[i].slot < atlasTexels ? atlasLight_[items_[i].slot]
                                                  : blockLight_[items_[i].slot - atlasTexels];
    out = (k0 == 0 ? glm::vec3(0.0f) : keep * out) + add * scratch[i]; // Eq. 9
  }
  done_ = k1;
  ++lightVersion_;
  samples_ += static_cast<double>(samples.load());
  if (opt.progress) opt.progress(1.0);
  return true;
}

void PackedLAO::copyEngineLight() {
  const std::vector<glm::vec3>& light = engine_->pointLight();
  const std::size_t atlasTexels = atlasLight_.size(), gridSlots = atlasTexels + blockLight_.size();
  std::size_t i = 0;
  for (const auto& [slot, count] : runSlots_) {
    if (slot < atlasTexels)
      std::copy_n(&light[i], count, &atlasLight_[slot]);
    else if (slot < gridSlots)
      blockLight_[slot - atlasTexels] = light[i];
    else
      std::copy_n(&light[i], count, &gridLight_[slot - gridSlots]);
    i += static_cast<std::size_t>(count);
  }
  interpolateCoarseLight();
}

// Light LOD: trilinear interpolation of the 9^3 grid (points 2 voxels apart) at the block's texels. Eq. 9 is
// linear, so interpolating the running means equals the mean of the interpolated directions.
void PackedLAO::interpolateCoarseLight() {
  constexpr int G = kBlockSize / 2 + 1;
  const glm::ivec3 as = pv_.atlasSize();
  parallelFor(static_cast<long>(coarse_.size()), defaultThreadCount(), nullptr, [&](long c) {
    const LightLODBlock& cb = coarse_[c];
    const glm::ivec3 o = pv_.atlasOffset(cb.block);
    auto at = [&](int gx, int gy, int gz) {
      const int k = (gx == G - 1) | (gy == G - 1) << 1 | (gz == G - 1) << 2;
      if (k && cb.grids[k] != cb.grids[0]) { // a neighbour's point: the far coordinates become 0
        gx = k & 1 ? 0 : gx;
        gy = k & 2 ? 0 : gy;
        gz = k & 4 ? 0 : gz;
      }
      return gridLight_[cb.grids[k] + static_cast<std::size_t>((gz * G + gy) * G + gx)];
    };
    for (const std::uint16_t t : cb.texels) {
      const int x = t % kBlockSize, y = (t / kBlockSize) % kBlockSize, z = t / (kBlockSize * kBlockSize);
      glm::vec3 v(0.0f);
      float w = 0.0f; // 1, 2, 4 or 8 points at equal weights: texels sit on grid points or midway
      for (int gz = z / 2; gz <= (z + 1) / 2; ++gz)
        for (int gy = y / 2; gy <= (y + 1) / 2; ++gy)
          for (int gx = x / 2; gx <= (x + 1) / 2; ++gx, w += 1.0f) v += at(gx, gy, gz);
      atlasLight_[(static_cast<std::size_t>(o.z + z) * as.y + o.y + y) * as.x + o.x + x] = v / w;
    }
  });
}

std::size_t PackedLAO::lightBytes() const {
  return (atlasLight_.size() + blockLight_.size() + gridLight_.size()) * sizeof(glm::vec3);
}

std::vector<std::uint8_t> PackedLAO::computedMask() const {
  const std::size_t atlasTexels = atlasLight_.size(), gridSlots = atlasTexels + blockLight_.size();
  const glm::ivec3 as = pv_.atlasSize();
  std::vector<std::uint8_t> mask(gridSlots, 0);
  for (const Item& it : items_) mask[it.slot] = 1;
  for (const auto& [slot, count] : runSlots_)
    if (slot < gridSlots)
      std::fill_n(mask.begin() + static_cast<std::ptrdiff_t>(slot), slot < atlasTexels ? count : 1, 1);
  for (const LightLODBlock& cb : coarse_) {
    const glm::ivec3 at = pv_.atlasOffset(cb.block);
    for (const std::uint16_t t : cb.texels)
      mask[(static_cast<std::size_t>(at.z + t / (kBlockSize * kBlockSize)) * as.y + at.y +
            (t / kBlockSize) % kBlockSize) *
               as.x +
           at.x + t % kBlockSize] = 1;
  }
  return mask;
}

LightVolume PackedLAO::toLightVolume() const {
  return pv_.reconstructField(atlasLight_, blockLight_);
}

namespace {
// Packed source for the renderer: the interblock-interpolated CT and light (blended per sample, or read
// from caches reconstructed on the CT grid), steps of 2^L base steps in a level-L block but never past the
// first base-grid sample of the next block; empty blocks are skipped.
struct PackedSource {
  const PackedVolume& pv;
  const std::vector<glm::vec3>*atlasLight, *blockLight; // the light, blended per sample without a cache
  const BrickCache<std::int16_t>* huCache;              // null: blend per sample
  const BrickCache<glm::vec3>* lightCache;              // null: blend per sample
  float hu(const glm::vec3& p) const { return huCache ? huCache->trilinear<float>(p) : pv.sample(p); }
  glm::vec3 incident(const glm::vec3& p) const {
    return lightCache ? lightCache->trilinear<glm::vec3>(p) : pv.sampleField(*atlasLight, *blockLight, p);
  }
  int advance(const glm::vec3& o, const glm::vec3& di, double t, double step, bool* skip) const {
    const glm::vec3 p = o + static_cast<float>(t) * di;
    const glm::ivec3 nb = pv.pyramid().blockCounts();
    const glm::ivec3 b =
        glm::clamp(glm::ivec3(glm::floor((p + 0.5f) / float(kBlockSize))), glm::ivec3(0), nb - 1);
    const int block = pv.pyramid().blockIndex(b);
    double exit = 1e30;
    for (int a = 0; a < 3; ++a) { // di: index units per mm
      if (di[a] > 0.0f)
        exit = std::min(exit, ((b[a] + 1) * kBlockSize - 0.5 - o[a]) / di[a]);
      else if (di[a] < 0.0f)
        exit = std::min(exit, (b[a] * kBlockSize - 0.5 - o[a]) / di[a]);
    }
    const long entry = static_cast<long>(std::floor(exit / step)) + 1,
               n = static_cast<long>(std::llround(t / step));
    const long toNext = std::max(1L, entry - n);
    // Empty blocks are skipped whole: the TF gives zero opacity to every value they hold.
    *skip = pv.empty(block);
    return static_cast<int>(*skip ? toNext : std::min<long>(toNext, 1L << pv.levelAt(p)));
  }
};

} // namespace

PackedRenderer::PackedRenderer(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& params,
                               const PackedLAO* light, std::size_t cacheBytes)
    : pv_(pv), vp_(vp), params_(params) {
  vp.validate();
  params.validate();
  // Samples are taken in non-empty blocks only; their cells and gradient stencils reach one voxel into the
  // neighbours.
  const BlockPyramid& py = pv.pyramid();
  const glm::ivec3 nb = py.blockCounts();
  read_.assign(py.blockCount(), 0);
  for (int b = 0; b < py.blockCount(); ++b) {
    if (pv.empty(b)) continue;
    const glm::ivec3 c = py.blockCoord(b), lo = glm::max(c - 1, glm::ivec3(0)), hi = glm::min(c + 1, nb - 1);
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) read_[py.blockIndex({x, y, z})] = 1;
  }
  readBlocks_ = static_cast<std::size_t>(std::count(read_.begin(), read_.end(), 1));
  huCached_ = BrickCache<std::int16_t>::bytesFor(readBlocks_) <= cacheBytes;
  lightCached_ = cacheBytesWanted(true) <= cacheBytes;
  if (huCached_) {
    hu_ = BrickCache<std::int16_t>(py.geometry(), read_);
    pv.reconstructBlocks(read_, &hu_);
  }
  if (light) updateLight(*light);
}

void PackedRenderer::setParameters(const LAOParameters& params) {
  params.validate();
  params_ = params;
}

std::size_t PackedRenderer::cacheBytesWanted(bool light) const {
  return BrickCache<std::int16_t>::bytesFor(readBlocks_) +
         (light ? BrickCache<glm::vec3>::bytesFor(readBlocks_) : 0);
}

void PackedRenderer::updateLight(const std::vector<glm::vec3>& atlasLight,
                                 const std::vector<glm::vec3>& blockLight) {
  if (atlasLight.size() != pv_.atlas().size() ||
      static_cast<int>(blockLight.size()) != pv_.pyramid().blockCount())
    throw Error(cat("packed renderer: light for ", atlasLight.size(), " texels and ", blockLight.size(),
                    " blocks, expected ", pv_.atlas().size(), " and ", pv_.pyramid().blockCount()));
  atlasLight_ = &atlasLight;
  blockLight_ = &blockLight;
  if (lightCached_) {
    if (!hasLight_) lightCache_ = BrickCache<glm::vec3>(pv_.pyramid().geometry(), read_);
    pv_.reconstructField(atlasLight, blockLight, read_, &lightCache_);
  }
  hasLight_ = true;
}

RGBImage PackedRenderer::render(const Camera& camera, const RenderSettings& s, RenderStats* stats) const {
  camera.validate();
  s.validate();
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  if (useLAO && !hasLight_)
    throw Error(cat("shading '", toString(s.shading), "' needs the packed LAO result"));
  const RenderContext ctx(pv_.pyramid().geometry(), vp_, params_, scalarRange(pv_.pyramid()), s);
  return renderWith(PackedSource{pv_, atlasLight_, blockLight_, huCached_ ? &hu_ : nullptr,
                                 lightCached_ ? &lightCache_ : nullptr},
                    pv_.pyramid().geometry(), ctx, camera, s, stats);
}

RGBImage renderPacked(const PackedVolume& pv, const VolumeProperty& vp, const LAOParameters& params,
                      const PackedLAO* light, const Camera& camera, const RenderSettings& s,
                      RenderStats* stats, bool exact) {
  if (!exact) return PackedRenderer(pv, vp, params, light).render(camera, s, stats);
  vp.validate();
  params.validate();
  camera.validate();
  s.validate();
  const bool useLAO = s.shading == Shading::LAO || s.shading == Shading::LAOPhong;
  if (useLAO && !light) throw Error(cat("shading '", toString(s.shading), "' needs the packed LAO result"));
  const RenderContext ctx(pv.pyramid().geometry(), vp, params, scalarRange(pv.pyramid()), s);
  return renderWith(PackedSource{pv, light ? &light->atlasLight() : nullptr,
                                 light ? &light->blockLight() : nullptr, nullptr, nullptr},
                    pv.pyramid().geometry(), ctx, camera, s, stats);
}

} // namespace lao
