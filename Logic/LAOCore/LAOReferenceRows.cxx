// The LAO pass over whole rows of voxels (the hot path of LAOReference::addDirections).
// For one direction, the m-th samples of all voxels of a row share their fractional position: the row
// is a shift by whole voxels along i. So the trilinear weights and the base address are computed once per
// sample index and the loop over the row reads consecutive voxels. Results equal trace() per voxel up to
// float rounding and trace()'s early termination (T < 1e-6).
#include "LAOCore/LAOReference.h"
#include "LAOCore/Parallel.h"
#include "LAOCore/Sampling.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace lao {

struct LAOReference::RowScratch {
  std::vector<float> T, ambient;
  // Emission per channel, and each sample's table entry, fraction and light weight, so that its three
  // channel loops vectorise (a loop with all six table reads does not).
  std::vector<float> emission[3], frac, gain;
  std::vector<float> sum[4]; // per point over the rays: weighted light, then emission per channel
  std::vector<int> inside, entry;
  void resize(std::size_t n) {
    for (std::vector<float>* v : {&T, &ambient, &emission[0], &emission[1], &emission[2], &frac, &gain,
                                  &sum[0], &sum[1], &sum[2], &sum[3]})
      v->resize(n);
    inside.resize(n);
    entry.resize(n);
  }
};

namespace {
// The sample loop works on 8 points at a time in GCC vector types (AVX2: one register each; plain x86-64:
// two), so every run, however short, takes the vector path: a row's last vector is filled with inactive
// lanes (inside = 0, so they change nothing), and its field reads past the row's end stay in the field's
// slack (PaddedField::kSlack) or repeat a valid point (loadPair).
constexpr int kLanes = 8;
typedef float F8 __attribute__((vector_size(32)));
typedef int I8 __attribute__((vector_size(32)));
typedef unsigned U8 __attribute__((vector_size(32)));
typedef std::int16_t H8 __attribute__((vector_size(16)));

int padded(int a, int b) {
  return a + ((b - a + kLanes - 1) & -kLanes);
}
// Unaligned vector loads and stores (by reference: vector returns would trip -Wpsabi in the plain clone).
template <typename V, typename T> [[gnu::always_inline]] inline void load(V& v, const T* p) {
  std::memcpy(&v, p, sizeof v);
}
template <typename V, typename T> [[gnu::always_inline]] inline void store(T* p, const V& v) {
  std::memcpy(p, &v, sizeof v);
}

// The field at x + k * stride (v0) and one voxel further (v1), k < 8. Strides 1 and 2 read whole vectors
// (at most 15 elements past the last point: PaddedField::kSlack); other strides read the first `valid`
// lanes and repeat lane 0 in the rest.
template <int S>
[[gnu::always_inline]] inline void loadPair(const std::int16_t* r, int x, int st, int valid, F8& v0, F8& v1) {
  if constexpr (S == 1) {
    H8 a, b;
    load(a, r + x);
    load(b, r + x + 1);
    v0 = __builtin_convertvector(__builtin_convertvector(a, I8), F8);
    v1 = __builtin_convertvector(__builtin_convertvector(b, I8), F8);
  } else if constexpr (S == 2) { // 8 (even, odd) pairs as little-endian 32-bit words: shifts split them
    I8 pairs;
    load(pairs, r + x);
    v0 = __builtin_convertvector(reinterpret_cast<I8>(reinterpret_cast<U8>(pairs) << 16) >> 16, F8);
    v1 = __builtin_convertvector(pairs >> 16, F8);
  } else {
    for (int k = 0; k < kLanes; ++k) {
      const int at = x + (k < valid ? k : 0) * st;
      v0[k] = r[at], v1[k] = r[at + 1];
    }
  }
}

// One sample index m over the points [a, b) of a row: trilinear field sample, Eq. 6's transmittance over the
// half steps before and after it, and its light (Eq. 8's emission when Emission, per channel after the
// loop). Points of a run are whole voxels apart, so they share fx, fy, fz. Same arithmetic as trace(), up
// to fused multiply-adds (1-2 ulp). S = 0: stride st.
template <int S, bool Emission>
inline void sampleRow(const std::int16_t* r00, const std::int16_t* r10, const std::int16_t* r01,
                      const std::int16_t* r11, const float* __restrict halfT, const float* const* emis,
                      float* __restrict T, float* __restrict amb, LAOReference::RowScratch& s,
                      const int* __restrict inside, int a, int b, int st, float fx, float fy, float fz,
                      float lo, float tMax, float w, int m, bool before, bool after) {
  int* __restrict entry = s.entry.data();
  float* __restrict frac = s.frac.data();
  float* __restrict gain = s.gain.data();
  const int end = b;
  b = padded(a, b);
  const F8 zero = {};
  for (int i = a; i < b; i += kLanes) {
    const int x = i * (S ? S : st);
    F8 v0, v1, c00, c10, c01, c11;
    loadPair<S>(r00, x, st, end - i, v0, v1);
    c00 = v0 + fx * (v1 - v0);
    loadPair<S>(r10, x, st, end - i, v0, v1);
    c10 = v0 + fx * (v1 - v0);
    loadPair<S>(r01, x, st, end - i, v0, v1);
    c01 = v0 + fx * (v1 - v0);
    loadPair<S>(r11, x, st, end - i, v0, v1);
    c11 = v0 + fx * (v1 - v0);
    const F8 c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    // Clamped for the padding lanes only (they may read any field value): the others lie in [0, tMax].
    F8 t = c0 + fz * (c1 - c0) - lo;
    t = t > zero ? t : zero;
    t = t < tMax ? t : zero + tMax;
    const I8 e = __builtin_convertvector(t, I8);
    const F8 f = t - __builtin_convertvector(e, F8);
    F8 h0, h1;
    for (int k = 0; k < kLanes; ++k) h0[k] = halfT[e[k]], h1[k] = halfT[e[k] + 1];
    const F8 h = h0 + f * (h1 - h0);
    I8 in;
    F8 Ti, Ai;
    load(in, inside + i);
    load(Ti, T + i);
    load(Ai, amb + i);
    const I8 active = in > m;
    const F8 Tb = before ? Ti * h : Ti, g = active ? w * Tb : zero;
    store(amb + i, Ai + g);
    if constexpr (Emission) store(entry + i, e), store(frac + i, f), store(gain + i, g);
    store(T + i, active ? (after ? Tb * h : Tb) : Ti);
  }
  if constexpr (Emission)
    for (int c = 0; c < 3; ++c) {
      const float* __restrict t = emis[c];
      float* __restrict em = s.emission[c].data();
      for (int i = a; i < b; ++i) {
        const int e = entry[i];
        em[i] += gain[i] * (t[e] + frac[i] * (t[e + 1] - t[e]));
      }
    }
}
} // namespace

// AVX2 + FMA where the CPU has them (chosen at load time), plain x86-64 otherwise. Stride: the points'
// spacing when known at compile time (1: CT rows and 16^3 blocks, 2: 8^3 blocks and light-LOD grids), or 0.
// ThreadSanitizer instruments the clones' load-time resolver, which runs before its runtime exists (a crash
// at start-up): TSan builds take the default clone only.
#if defined(__SANITIZE_THREAD__)
#define LAO_ROW_KERNEL_CLONES
#else
#define LAO_ROW_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
template <bool Emission, int Stride>
LAO_ROW_KERNEL_CLONES void LAOReference::traceRunImpl(const Run& run, const Ray* rays, const float* weights,
                                                      int nRays, glm::vec3* out, long* samples,
                                                      RowScratch& s) const {
  // Points [first, first + count) of the run that starts at run.start: a part of a row (a region update)
  // computes each point exactly as the whole row does.
  const int i0 = run.first, i1 = run.first + run.count, st = Stride ? Stride : run.stride;
  const glm::ivec3 d = setup_.geometry.dims;
  const std::size_t px = static_cast<std::size_t>(d.x) + 2, py = static_cast<std::size_t>(d.y) + 2;
  const std::int16_t* vox = padded_.data();
  const float* halfT = setup_.halfT.data();
  const float* emis[3] = {emissionPlanar_[0].data(), emissionPlanar_[1].data(), emissionPlanar_[2].data()};
  const float lo = static_cast<float>(setup_.range.lo);
  const float tMax = static_cast<float>(setup_.halfT.size() - 2) + 0.5f; // the spare entry is read at the top
  const int M = setup_.samplesPerRay();
  float* __restrict T = s.T.data(); // the scratch rows alias nothing the loop reads
  float* __restrict amb = s.ambient.data();
  float *__restrict eR = s.emission[0].data(), *__restrict eG = s.emission[1].data(),
                    *__restrict eB = s.emission[2].data();
  int* inside = s.inside.data();
  float *__restrict sA = s.sum[0].data(), *__restrict sR = s.sum[1].data(), *__restrict sG = s.sum[2].data(),
                    *__restrict sB = s.sum[3].data();
  std::fill_n(sA + i0, run.count, 0.0f);
  if constexpr (Emission)
    std::fill_n(sR + i0, run.count, 0.0f), std::fill_n(sG + i0, run.count, 0.0f),
        std::fill_n(sB + i0, run.count, 0.0f);
  long taken = 0;
  for (int r = 0; r < nRays; ++r) {
    const Ray& ray = rays[r];
    const float l = ray.lInner;
    const glm::vec3 q0 = run.start + ray.firstOffset;
    insideCounts(ray, q0, st, i0, i1, inside);
    int maxInside = 0;
    std::fill_n(inside + i1, kLanes, 0);
    for (int i = i0; i < i1 + kLanes; ++i) {
      maxInside = std::max(maxInside, inside[i]);
      T[i] = 1.0f;
      amb[i] = 0.0f;
      if constexpr (Emission) eR[i] = eG[i] = eB[i] = 0.0f;
    }
    int a = i0, b = i1; // voxels whose rays are still inside; the set only shrinks as m grows
    for (int m = 0; m < maxInside; ++m) {
      while (a < b && inside[a] <= m) ++a;
      while (b > a && inside[b - 1] <= m) --b;
      if (a >= b) break;
      const glm::vec3 p = q0 + static_cast<float>(m) * ray.step + glm::vec3(1.0f); // +1: padding
      const glm::vec3 f0 = glm::floor(p);
      const float fx = p.x - f0.x, fy = p.y - f0.y, fz = p.z - f0.z;
      const std::int16_t* base = vox +
                                 (static_cast<std::size_t>(f0.z) * py + static_cast<std::size_t>(f0.y)) * px +
                                 static_cast<int>(f0.x);
      const std::int16_t* r00 = base;
      const std::int16_t* r10 = base + px;
      const std::int16_t* r01 = base + px * py;
      const std::int16_t* r11 = base + px * py + px;
      const float w = (m == 0 || m == M - 1) ? 0.5f * l : l;
      const bool before = m > 0, after = m < M - 1;
      sampleRow<Stride, Emission>(r00, r10, r01, r11, halfT, emis, T, amb, s, inside, a, b, st, fx, fy, fz,
                                  lo, tMax, w, m, before, after);
    }
    const float wr = weights[r];
    for (int i = i0; i < i1; ++i) {
      const int n = inside[i];
      // Light of the samples past the exit: empty space, sum of their l_i = 1 - (those taken).
      const float lit = n == 0 ? 0.0f : (n >= M ? 1.0f : 0.5f * l + static_cast<float>(n - 1) * l);
      const float rest = 1.0f - lit;
      sA[i] += wr * (amb[i] + T[i] * (rest > 0.0f ? rest : 0.0f));
      if constexpr (Emission) sR[i] += wr * eR[i], sG[i] += wr * eG[i], sB[i] += wr * eB[i];
      taken += n;
    }
  }
  for (int i = i0; i < i1; ++i)
    out[i - i0] += Emission ? glm::vec3(sA[i]) + glm::vec3(sR[i], sG[i], sB[i]) : glm::vec3(sA[i]);
  *samples += taken;
}

// insideCount() at the points q0 + (i * stride, 0, 0) of a row, first <= i < end, into out[i], with the same
// float expressions (so the same counts): the y and z bounds are the row's, only x and the clip planes vary.
void LAOReference::insideCounts(const Ray& ray, const glm::vec3& q0, int stride, int first, int end,
                                int* out) const {
  const glm::ivec3 d = setup_.geometry.dims;
  float mYZ = static_cast<float>(setup_.steps);
  for (int a = 1; a < 3; ++a) {
    const float q = q0[a], v = ray.step[a];
    if (q < 0.0f || q > static_cast<float>(d[a] - 1)) return void(std::fill(out + first, out + end, 0));
    if (v > 0.0f)
      mYZ = std::min(mYZ, (static_cast<float>(d[a] - 1) - q) / v);
    else if (v < 0.0f)
      mYZ = std::min(mYZ, -q / v);
  }
  const float vx = ray.step.x, last = static_cast<float>(d.x - 1);
  if (setup_.clipIndex.empty()) { // the loop below without planes, branch-free per sign of vx (vectorises)
    auto counts = [&](auto xLimit) {
      for (int i = first; i < end; ++i) {
        const float x = q0.x + static_cast<float>(i * stride), l = xLimit(x), m = l < mYZ ? l : mYZ;
        const float mc = m > -1.0f ? m : -1.0f; // keeps the conversion in range in every lane
        out[i] = x < 0.0f || x > last || mc < 0.0f ? 0 : static_cast<int>(mc) + 1;
      }
    };
    if (vx > 0.0f)
      counts([&](float x) { return (last - x) / vx; });
    else if (vx < 0.0f)
      counts([&](float x) { return -x / vx; });
    else
      counts([&](float) { return mYZ; });
    return;
  }
  for (int i = first; i < end; ++i) {
    const glm::vec3 q = q0 + glm::vec3(static_cast<float>(i * stride), 0.0f, 0.0f);
    float mMax = mYZ;
    bool outside = q.x < 0.0f || q.x > last;
    if (vx > 0.0f)
      mMax = std::min(mMax, (last - q.x) / vx);
    else if (vx < 0.0f)
      mMax = std::min(mMax, -q.x / vx);
    for (const glm::vec4& c : setup_.clipIndex) {
      const float at0 = glm::dot(glm::vec3(c), q) + c.w, dn = glm::dot(glm::vec3(c), ray.step);
      if (dn < 0.0f)
        mMax = std::min(mMax, -at0 / dn);
      else
        outside = outside || at0 < 0.0f;
    }
    out[i] = outside || mMax < 0.0f ? 0 : static_cast<int>(mMax) + 1;
  }
}

void LAOReference::traceRun(const Run& run, const Ray* rays, const float* weights, int nRays, glm::vec3* out,
                            long* samples) const {
  thread_local RowScratch s;
  s.resize(static_cast<std::size_t>(std::max(setup_.geometry.dims.x, run.first + run.count)) + kLanes);
  const bool emissive = setup_.emissive;
  if (emissive && run.stride == 1)
    traceRunImpl<true, 1>(run, rays, weights, nRays, out, samples, s);
  else if (emissive && run.stride == 2)
    traceRunImpl<true, 2>(run, rays, weights, nRays, out, samples, s);
  else if (emissive)
    traceRunImpl<true, 0>(run, rays, weights, nRays, out, samples, s);
  else if (run.stride == 1)
    traceRunImpl<false, 1>(run, rays, weights, nRays, out, samples, s);
  else if (run.stride == 2)
    traceRunImpl<false, 2>(run, rays, weights, nRays, out, samples, s);
  else
    traceRunImpl<false, 0>(run, rays, weights, nRays, out, samples, s);
}

// Visible voxels: a cell can be visible only if some HU between its corners' min and max has non-zero
// opacity, and the renderer reads a voxel's light from samples in the cells within kLightReadReach of its
// own 8 (the quadratic read: cells whose corners lie within 2 voxels). The 5x5x5 min/max (separable, each
// axis as two 3-wide passes) bounds all of them at once.
std::vector<std::uint8_t> visibleVoxels(const Volume& ct, const VolumeProperty& vp) {
  const glm::ivec3 d = ct.dims();
  const std::size_t sy = static_cast<std::size_t>(d.x), sz = sy * d.y, N = sz * d.z;
  const HURange range = scalarRange(ct);
  std::vector<int> prefix(range.hi - range.lo + 2, 0);
  for (int hu = range.lo; hu <= range.hi; ++hu)
    prefix[hu - range.lo + 1] = prefix[hu - range.lo] + (vp.scalarOpacity.evaluate(hu) > 0.0 ? 1 : 0);
  std::vector<std::int16_t> mn, mx, mn2, mx2;
  assignLarge(mn, N, std::int16_t(0));
  assignLarge(mx, N, std::int16_t(0));
  assignLarge(mn2, N, std::int16_t(0));
  assignLarge(mx2, N, std::int16_t(0));
  const std::int16_t* v = ct.voxels.data();
  static_assert(kLightReadReach <= 0.5f, "the 5-wide window covers reads up to 1/2 voxel past a sample");
  parallelFor(static_cast<long>(d.y) * d.z, defaultThreadCount(), nullptr, [&](long row) {
    const std::size_t b = static_cast<std::size_t>(row) * sy;
    for (int i = 0; i < d.x; ++i) {
      std::int16_t lo = v[b + i], hi = lo;
      for (int o = std::max(0, i - 2); o <= std::min(d.x - 1, i + 2); ++o)
        lo = std::min(lo, v[b + o]), hi = std::max(hi, v[b + o]);
      mn[b + i] = lo;
      mx[b + i] = hi;
    }
  });
  // y then z: out-of-place over whole rows, so every access is contiguous.
  auto pass = [&](const std::vector<std::int16_t>& lo, const std::vector<std::int16_t>& hi,
                  std::vector<std::int16_t>& lo2, std::vector<std::int16_t>& hi2, std::size_t stride, int n) {
    parallelFor(static_cast<long>(d.y) * d.z, defaultThreadCount(), nullptr, [&](long row) {
      const std::size_t b = static_cast<std::size_t>(row) * sy;
      const int t = static_cast<int>(stride == sy ? row % d.y : row / d.y); // position along the pass axis
      const std::size_t prev = t > 0 ? b - stride : b, next = t + 1 < n ? b + stride : b;
      for (int i = 0; i < d.x; ++i) {
        lo2[b + i] = std::min({lo[prev + i], lo[b + i], lo[next + i]});
        hi2[b + i] = std::max({hi[prev + i], hi[b + i], hi[next + i]});
      }
    });
  };
  pass(mn, mx, mn2, mx2, sy, d.y);
  pass(mn2, mx2, mn, mx, sy, d.y);
  pass(mn, mx, mn2, mx2, sz, d.z);
  pass(mn2, mx2, mn, mx, sz, d.z);
  std::vector<std::uint8_t> visible;
  assignLarge(visible, N, std::uint8_t(0));
  parallelFor(static_cast<long>(d.z), defaultThreadCount(), nullptr, [&](long k) {
    for (std::size_t i = k * sz; i < (k + 1) * sz; ++i)
      visible[i] = prefix[mx[i] - range.lo + 1] - prefix[mn[i] - range.lo] > 0;
  });
  return visible;
}

void LAOReference::buildActive(bool skipEmpty) {
  const glm::ivec3 d = setup_.geometry.dims;
  const std::vector<glm::vec4>& clip = setup_.clipIndex;
  if (skipEmpty && visible_.empty()) visible_ = visibleVoxels(*ct_, vp_); // kept for region updates
  const std::vector<std::uint8_t>& visible = visible_;
  runs_.clear();
  activeCount_ = 0;
  const glm::ivec3 lo = glm::max(litLo_, glm::ivec3(0)), end = glm::min(litHi_ + glm::ivec3(1), d);
  for (int k = lo.z; k < end.z; ++k)
    for (int j = lo.y; j < end.y; ++j) {
      const std::size_t b = (static_cast<std::size_t>(k) * d.y + j) * d.x;
      auto active = [&](int i) {
        if (skipEmpty && !visible[b + i]) return false;
        return !removedByClip(clip, glm::vec3(i, j, k));
      };
      for (int i = lo.x; i < end.x;) {
        while (i < end.x && !active(i)) {
          // A removed voxel next to the kept region: a single-point run at its projection onto the cut.
          if ((!skipEmpty || visible[b + i]) && removedByClip(clip, glm::vec3(i, j, k)) &&
              nearKept(clip, glm::vec3(i, j, k), 1.0f)) {
            runs_.push_back({projectToKept(clip, glm::vec3(i, j, k)), 1, 1, activeCount_, b + i});
            activeCount_ += 1;
          }
          ++i;
        }
        const int i0 = i;
        while (i < end.x && active(i)) ++i;
        if (i > i0) { // from the row's start: a point's arithmetic does not depend on where its run begins
          runs_.push_back({glm::vec3(0, j, k), i - i0, 1, activeCount_, b + i0, i0});
          activeCount_ += static_cast<std::size_t>(i - i0);
        }
      }
    }
  activeFor_ = skipEmpty;
}

} // namespace lao
