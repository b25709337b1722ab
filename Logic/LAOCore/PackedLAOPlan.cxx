#include "LAOCore/PackedLAOPlan.h"

#include "LAOCore/Classification.h"
#include "LAOCore/Parallel.h"
#include "LAOCore/Sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace lao {

using namespace multires;

namespace {

std::vector<std::uint8_t> dilate(const BlockPyramid& py, const std::vector<std::uint8_t>& in,
                                 const glm::ivec3& reach) {
  const glm::ivec3 nb = py.blockCounts();
  std::vector<std::uint8_t> out(in.size(), 0);
  for (int b = 0; b < py.blockCount(); ++b) {
    if (!in[b]) continue;
    const glm::ivec3 c = py.blockCoord(b), lo = glm::max(c - reach, glm::ivec3(0)),
                     hi = glm::min(c + reach, nb - 1);
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) out[py.blockIndex({x, y, z})] = 1;
  }
  return out;
}

// Per texel along one axis of a block: where it sits, and the voxels whose cells it weighs in. Inside a
// block a texel weighs in within one sample spacing f; the first and last texel also across the gap to the
// neighbour's hull, (f + f_neighbour) / 2 (the coarsest neighbour of that side, diagonals included).
struct AxisWindows {
  std::vector<float> centre;
  std::vector<int> lo, hi; // voxel window, empty when lo > hi
  float reach = 0.0f;      // largest reach on this axis
};

AxisWindows axisWindows(const PackedVolume& pv, int block, int axis, int n, float f) {
  const BlockPyramid& py = pv.pyramid();
  const glm::ivec3 nb = py.blockCounts(), bc = py.blockCoord(block);
  const int d = py.geometry().dims[axis];
  auto sideSpacing = [&](int side) { // coarsest spacing of the 9 blocks on that side, 0 at the volume edge
    const int at = bc[axis] + side;
    if (at < 0 || at >= nb[axis]) return 0.0f;
    float s = 0.0f;
    for (int u = -1; u <= 1; ++u)
      for (int v = -1; v <= 1; ++v) {
        glm::ivec3 q = bc;
        q[axis] = at;
        q[(axis + 1) % 3] += u;
        q[(axis + 2) % 3] += v;
        q = glm::clamp(q, glm::ivec3(0), nb - 1);
        s = std::max(s, sampleSpacing(pv.level(py.blockIndex(q))));
      }
    return s;
  };
  const float below = sideSpacing(-1), above = sideSpacing(1);
  AxisWindows w;
  const float o = static_cast<float>(bc[axis] * kBlockSize);
  for (int j = 0; j < n; ++j) {
    const float c = o + (j + 0.5f) * f - 0.5f;
    const float rlo = j > 0 || below == 0.0f ? f : 0.5f * (f + below);
    const float rhi = j < n - 1 || above == 0.0f ? f : 0.5f * (f + above);
    // Cells [v, v + 1] inside the volume that meet the open interval (c - rlo, c + rhi) widened by the
    // renderer's light read (kLightReadReach), as voxel corners.
    const float readLo = c - rlo - kLightReadReach, readHi = c + rhi + kLightReadReach;
    const int cellLo = std::max(0, static_cast<int>(std::floor(readLo - 1.0f)) + 1);
    const int cellHi = std::min(d - 2, static_cast<int>(std::ceil(readHi)) - 1);
    w.centre.push_back(c);
    w.lo.push_back(cellLo);
    w.hi.push_back(cellLo > cellHi ? cellLo - 1 : cellHi + 1);
    w.reach = std::max({w.reach, rlo, rhi});
  }
  return w;
}

struct BlockPlan {
  std::vector<LAOReference::Run> runs;
  std::vector<std::size_t> slots;
  glm::vec3 lo{1e30f}, hi{-1e30f};       // bounding box of the points
  std::vector<std::uint16_t> gridTexels; // light LOD: the texels its grid fills
};

constexpr int kGrid = kBlockSize / 2 + 1; // light-LOD grid points per block edge

// Light LOD (PackedLAO.h): 16^3 blocks whose grid's far plane is inside the volume and whose LAO opacity
// and emission vary by at most the contrast over the block's [min, max].
std::vector<std::uint8_t> lightLODBlocks(const PackedVolume& pv, const LAOSetup& setup, LightLOD lod) {
  const BlockPyramid& py = pv.pyramid();
  std::vector<std::uint8_t> coarse(py.blockCount(), 0);
  if (!lod.on()) return coarse;
  std::vector<float> alpha, emission;
  for (std::size_t i = 0; i < setup.tau.size(); ++i) {
    alpha.push_back(1.0f - std::exp(-setup.tau[i]));
    const glm::vec3& e = setup.emission[i];
    emission.push_back(std::max({e.x, e.y, e.z}));
  }
  const glm::ivec3 d = py.geometry().dims;
  for (int b = 0; b < py.blockCount(); ++b) {
    if (pv.level(b) != 0 || glm::any(glm::greaterThan((py.blockCoord(b) + 1) * kBlockSize, d - 1))) continue;
    const int i0 = py.minimum(b) - setup.range.lo, i1 = py.maximum(b) - setup.range.lo;
    const auto [aLo, aHi] = std::minmax_element(alpha.begin() + i0, alpha.begin() + i1 + 1);
    const auto [eLo, eHi] = std::minmax_element(emission.begin() + i0, emission.begin() + i1 + 1);
    coarse[b] = *aHi - *aLo <= lod.contrast && *eHi - *eLo <= lod.contrast;
  }
  return coarse;
}

// The grid points a block's texels interpolate from: texel j reads grid points j / 2 and (j + 1) / 2.
std::vector<std::uint8_t> gridSupport(const std::vector<std::uint16_t>& texels) {
  std::vector<std::uint8_t> grid(kGrid * kGrid * kGrid, 0);
  for (const std::uint16_t t : texels) {
    const int x = t % kBlockSize, y = (t / kBlockSize) % kBlockSize, z = t / (kBlockSize * kBlockSize);
    for (int gz = z / 2; gz <= (z + 1) / 2; ++gz)
      for (int gy = y / 2; gy <= (y + 1) / 2; ++gy)
        for (int gx = x / 2; gx <= (x + 1) / 2; ++gx) grid[(gz * kGrid + gy) * kGrid + gx] = 1;
  }
  return grid;
}

// Per HU of the setup's range, as prefix counts (a range query is two reads): visible (main opacity > 0),
// and active (visible, or optical depth or emission in the LAO pass).
class HUClasses {
public:
  HUClasses(const VolumeProperty& vp, const LAOSetup& setup)
      : lo_(setup.range.lo), span_(setup.range.hi - setup.range.lo),
        visible_(static_cast<std::size_t>(span_) + 2, 0), active_(visible_) {
    for (int hu = setup.range.lo; hu <= setup.range.hi; ++hu) {
      const int i = hu - lo_;
      const bool visible = vp.scalarOpacity.evaluate(hu) > 0.0;
      visible_[i + 1] = visible_[i] + visible;
      active_[i + 1] = active_[i] + (visible || setup.tau[i] > 0.0f || setup.emission[i] != glm::vec3(0.0f));
    }
  }
  bool anyVisible(int lo, int hi) const { return any(visible_, lo, hi); }
  bool anyActive(int lo, int hi) const { return any(active_, lo, hi); }

private:
  bool any(const std::vector<int>& prefix, int lo, int hi) const {
    lo = std::clamp(lo - lo_, 0, span_);
    hi = std::clamp(hi - lo_, 0, span_);
    return lo <= hi && prefix[hi + 1] - prefix[lo] > 0;
  }
  int lo_, span_;
  std::vector<int> visible_, active_;
};

// Blocks whose texels may need light: not empty with only empty neighbours, and visible values near them.
// A texel's window stays within its block's 26 neighbours, whose voxels blend samples of their own
// neighbours: the values there lie in the union of [min, max] over the 5^3 blocks around.
std::vector<std::uint8_t> tracedBlocks(const PackedVolume& pv, const HUClasses& hu) {
  const BlockPyramid& py = pv.pyramid();
  const glm::ivec3 nb = py.blockCounts();
  std::vector<std::uint8_t> traced(py.blockCount(), 0);
  for (int b = 0; b < py.blockCount(); ++b) {
    const glm::ivec3 c = py.blockCoord(b);
    bool nonEmptyNear = false;
    int lo = 32767, hi = -32768;
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const glm::ivec3 q = c + glm::ivec3(dx, dy, dz);
          if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, nb))) continue;
          const int o = py.blockIndex(q);
          lo = std::min<int>(lo, py.minimum(o));
          hi = std::max<int>(hi, py.maximum(o));
          nonEmptyNear =
              nonEmptyNear || (std::abs(dx) <= 1 && std::abs(dy) <= 1 && std::abs(dz) <= 1 && !pv.empty(o));
        }
    traced[b] = nonEmptyNear && hu.anyVisible(lo, hi);
  }
  return traced;
}

// What the per-block phases read, the same for every block.
struct PlanInputs {
  const PackedVolume& pv;
  const LAOSetup& setup;
  const HUClasses& hu;
  const std::int16_t* origin;              // the field: voxel (x, y, z) at origin[x + y * px + z * pxy]
  std::size_t px, pxy;                     //
  const std::vector<std::uint8_t>& coarse; // per block: light LOD (its texels read a 9^3 grid)
  std::size_t atlasTexels;
  glm::ivec3 atlasSize;
  glm::vec3 last; // the volume's last voxel
};

// The field's [min, max] over each texel's window box, separably: x, then y here, giving per window row z
// and texel (j, k) lo2/hi2[((z - z0) * n + k) * n + j] (z0: the first row); the caller takes z. False when
// no texel of the block has a window.
bool windowRangesXY(const PlanInputs& in, const AxisWindows (&w)[3], int n, std::vector<std::int16_t>& lo2,
                    std::vector<std::int16_t>& hi2, int* z0Out) {
  auto span = [](const AxisWindows& a, int* lo, int* hi) { // union of the non-empty windows
    *lo = 1 << 30;
    *hi = -1;
    for (std::size_t j = 0; j < a.lo.size(); ++j)
      if (a.lo[j] <= a.hi[j]) *lo = std::min(*lo, a.lo[j]), *hi = std::max(*hi, a.hi[j]);
  };
  int y0, y1, z0, z1;
  span(w[1], &y0, &y1);
  span(w[2], &z0, &z1);
  if (y1 < y0 || z1 < z0) return false;
  const int ny = y1 - y0 + 1, nz = z1 - z0 + 1;
  thread_local std::vector<std::int16_t> lo1, hi1;
  lo1.assign(static_cast<std::size_t>(n) * ny * nz, 32767);
  hi1.assign(lo1.size(), -32768);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      const std::int16_t* row =
          in.origin + static_cast<std::size_t>(z) * in.pxy + static_cast<std::size_t>(y) * in.px;
      for (int j = 0; j < n; ++j) {
        std::int16_t mn = 32767, mx = -32768;
        for (int x = w[0].lo[j]; x <= w[0].hi[j]; ++x) mn = std::min(mn, row[x]), mx = std::max(mx, row[x]);
        const std::size_t at = (static_cast<std::size_t>(z - z0) * ny + (y - y0)) * n + j;
        lo1[at] = mn;
        hi1[at] = mx;
      }
    }
  lo2.assign(static_cast<std::size_t>(n) * n * nz, 32767);
  hi2.assign(lo2.size(), -32768);
  for (int z = 0; z < nz; ++z)
    for (int k = 0; k < n; ++k)
      for (int y = w[1].lo[k]; y <= w[1].hi[k]; ++y)
        for (int j = 0; j < n; ++j) {
          const std::size_t from = (static_cast<std::size_t>(z) * ny + (y - y0)) * n + j,
                            to = (static_cast<std::size_t>(z) * n + k) * n + j;
          lo2[to] = std::min(lo2[to], lo1[from]);
          hi2[to] = std::max(hi2[to], hi1[from]);
        }
  *z0Out = z0;
  return true;
}

// The points of block b (n^3 texels f voxels apart) from the window ranges: needed texels in rows, cut where
// a texel is not needed, removed or clamped into the volume; those as single points (removed ones near the
// kept region at their projection onto the cut, farther ones skipped). A gridded block only records which
// texels its grid must fill.
void addTexelPoints(const PlanInputs& in, int b, int n, float f, const AxisWindows (&w)[3],
                    const std::vector<std::int16_t>& lo2, const std::vector<std::int16_t>& hi2, int z0,
                    BlockPlan& out) {
  const bool stored = in.pv.level(b) != kEmptyLevel;
  const glm::ivec3 at = stored ? in.pv.atlasOffset(b) : glm::ivec3(0);
  const glm::ivec3& as = in.atlasSize;
  const glm::vec3& last = in.last;
  const std::vector<glm::vec4>& clip = in.setup.clipIndex;
  const bool gridded = in.coarse[b] != 0; // its texels only say which grid points they read
  auto slotOf = [&](int j, int k, int l) {
    return stored ? (static_cast<std::size_t>(at.z + l) * as.y + at.y + k) * as.x + at.x + j
                  : in.atlasTexels + b;
  };
  auto addPoint = [&](const glm::vec3& pt, int count, std::size_t slot0) {
    out.runs.push_back({pt, count, static_cast<int>(f), 0});
    out.slots.push_back(slot0);
    out.lo = glm::min(out.lo, pt);
    out.hi = glm::max(out.hi, pt + glm::vec3(f * (count - 1), 0.0f, 0.0f));
  };
  const float reach = std::max({w[0].reach, w[1].reach, w[2].reach});
  for (int l = 0; l < n; ++l)
    for (int k = 0; k < n; ++k) {
      int runStart = -1;
      auto flush = [&](int end) {
        if (runStart < 0) return;
        addPoint(glm::vec3(w[0].centre[runStart], std::min(w[1].centre[k], last.y),
                           std::min(w[2].centre[l], last.z)),
                 end - runStart, slotOf(runStart, k, l));
        runStart = -1;
      };
      for (int j = 0; j < n; ++j) {
        std::int16_t mn = 32767, mx = -32768;
        for (int z = w[2].lo[l]; z <= w[2].hi[l]; ++z) {
          const std::size_t from = (static_cast<std::size_t>(z - z0) * n + k) * n + j;
          mn = std::min(mn, lo2[from]);
          mx = std::max(mx, hi2[from]);
        }
        const bool needed = mn <= mx && in.hu.anyVisible(mn, mx);
        const glm::vec3 c(w[0].centre[j], w[1].centre[k], w[2].centre[l]);
        const glm::vec3 pt = glm::min(c, last); // edge-block texels past the volume: nearest point inside
        const bool removed = removedByClip(clip, pt);
        if (gridded) { // traced on the grid (the engine projects removed grid points onto the cut)
          if (needed && (!removed || nearKept(clip, pt, reach)))
            out.gridTexels.push_back(static_cast<std::uint16_t>((l * kBlockSize + k) * kBlockSize + j));
          continue;
        }
        if (!needed || removed || pt.x != c.x) {
          flush(j);
          if (!needed) continue;
          if (!removed)
            addPoint(pt, 1, slotOf(j, k, l));
          else if (nearKept(clip, pt, reach))
            addPoint(projectToKept(clip, pt), 1, slotOf(j, k, l));
          continue;
        }
        if (runStart < 0) runStart = j;
      }
      flush(n);
    }
}

// One traced block's plan: its texels' windows, the field's range over each, and the points to trace.
BlockPlan planBlock(const PlanInputs& in, int b) {
  BlockPlan out;
  const int L = in.pv.level(b);
  const int n = samplesPerEdge(L == kEmptyLevel ? kLevels - 1 : L);
  const float f = static_cast<float>(kBlockSize) / n;
  const AxisWindows w[3] = {axisWindows(in.pv, b, 0, n, f), axisWindows(in.pv, b, 1, n, f),
                            axisWindows(in.pv, b, 2, n, f)};
  thread_local std::vector<std::int16_t> lo2, hi2;
  int z0 = 0;
  if (windowRangesXY(in, w, n, lo2, hi2, &z0)) addTexelPoints(in, b, n, f, w, lo2, hi2, z0, out);
  return out;
}

// Per far-plane pattern k (x = 1, y = 2, z = 4) of block b's grid: the item whose grid holds those points
// (the neighbour across those planes when it is gridded and traced too, else b's own).
std::array<int, 8> gridOwners(const BlockPyramid& py, const std::vector<std::uint8_t>& coarse,
                              const std::vector<int>& itemOf, int b) {
  const glm::ivec3 nb = py.blockCounts(), c = py.blockCoord(b);
  std::array<int, 8> o;
  for (int k = 0; k < 8; ++k) {
    const glm::ivec3 q = c + glm::ivec3(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const int qb = glm::all(glm::lessThan(q, nb)) ? py.blockIndex(q) : -1;
    o[k] = qb >= 0 && coarse[qb] && itemOf[qb] >= 0 ? itemOf[qb] : itemOf[b];
  }
  return o;
}

// Light-LOD grids: the points a block's texels read. A point on a far plane (x, y or z = 8) is a point of
// the neighbour's grid across those planes when that block is gridded too, so blocks share their faces
// (8^3 points per block instead of 9^3) and the grid rows of a line of blocks join into one run.
void addGridRuns(const BlockPyramid& py, const std::vector<int>& tracedList, const std::vector<int>& itemOf,
                 const std::vector<std::uint8_t>& coarse, const std::vector<std::size_t>& gridBase,
                 std::vector<BlockPlan>& perBlock) {
  std::vector<std::vector<std::uint8_t>> support(tracedList.size());
  parallelFor(static_cast<long>(tracedList.size()), defaultThreadCount(), nullptr, [&](long i) {
    if (!perBlock[i].gridTexels.empty()) support[i] = gridSupport(perBlock[i].gridTexels);
  });
  // Far-plane points move to the grid that owns them.
  for (std::size_t i = 0; i < tracedList.size(); ++i) {
    if (support[i].empty()) continue;
    const std::array<int, 8> o = gridOwners(py, coarse, itemOf, tracedList[i]);
    for (int z = 0; z < kGrid; ++z)
      for (int y = 0; y < kGrid; ++y)
        for (int x = 0; x < kGrid; ++x) {
          const int k = (x == kGrid - 1) | (y == kGrid - 1) << 1 | (z == kGrid - 1) << 2;
          std::uint8_t& own = support[i][(z * kGrid + y) * kGrid + x];
          if (!k || !own || o[k] == static_cast<int>(i)) continue;
          const int g = kGrid - 1;
          std::vector<std::uint8_t>& to = support[o[k]];
          if (to.empty()) to.assign(kGrid * kGrid * kGrid, 0);
          to[((z - (k >> 2 & 1) * g) * kGrid + y - (k >> 1 & 1) * g) * kGrid + x - (k & 1) * g] = 1;
          own = 0;
        }
  }
  // Each grid's points as runs of stride 2.
  for (std::size_t i = 0; i < tracedList.size(); ++i) {
    if (support[i].empty()) continue;
    BlockPlan& bp = perBlock[i];
    const glm::vec3 o(py.blockCoord(tracedList[i]) * kBlockSize);
    for (int z = 0; z < kGrid; ++z)
      for (int y = 0; y < kGrid; ++y)
        for (int x = 0; x < kGrid;) {
          const std::size_t row = (static_cast<std::size_t>(z) * kGrid + y) * kGrid;
          if (!support[i][row + x]) {
            ++x;
            continue;
          }
          const int x0 = x;
          while (x < kGrid && support[i][row + x]) ++x;
          const glm::vec3 pt = o + 2.0f * glm::vec3(x0, y, z);
          bp.runs.push_back({pt, x - x0, 2, 0});
          bp.slots.push_back(gridBase[i] + row + x0);
          bp.lo = glm::min(bp.lo, pt);
          bp.hi = glm::max(bp.hi, pt + glm::vec3(2.0f * (x - x0 - 1), 0.0f, 0.0f));
        }
  }
}

struct Piece {
  LAOReference::Run run;
  std::size_t slot;
};

// The blocks' runs as pieces (run, first slot) in block order, their light-LOD blocks into plan.coarse, and
// in *rays the blocks the rays read up to R from the points (plus the far corner of the last cell) that are
// not reconstructed yet. Empties perBlock.
std::vector<Piece> collectPieces(const PlanInputs& in, const std::vector<int>& tracedList,
                                 const std::vector<int>& itemOf, const std::vector<std::size_t>& gridBase,
                                 std::vector<BlockPlan>& perBlock, PackedLAOPlan& plan,
                                 std::vector<std::uint8_t>* rays) {
  const BlockPyramid& py = in.pv.pyramid();
  const glm::ivec3 nb = py.blockCounts();
  const int blocks = py.blockCount();
  std::vector<Piece> pieces;
  std::size_t runCount = 0;
  for (const BlockPlan& bp : perBlock) runCount += bp.runs.size();
  pieces.reserve(runCount);
  const glm::vec3 rayReach = glm::vec3(glm::dvec3(in.setup.radius) / py.geometry().spacing) + 1.0f;
  for (std::size_t i = 0; i < tracedList.size(); ++i) {
    BlockPlan& bp = perBlock[i];
    if (bp.runs.empty()) continue;
    for (std::size_t r = 0; r < bp.runs.size(); ++r) pieces.push_back({bp.runs[r], bp.slots[r]});
    if (!bp.gridTexels.empty()) {
      const std::array<int, 8> o = gridOwners(py, in.coarse, itemOf, tracedList[i]);
      LightLODBlock cb{tracedList[i], {}, std::move(bp.gridTexels)};
      for (int k = 0; k < 8; ++k) cb.grids[k] = gridBase[o[k]] - in.atlasTexels - blocks;
      plan.coarse.push_back(std::move(cb));
    }
    const glm::ivec3 lo =
        glm::clamp(glm::ivec3(glm::floor(glm::max(bp.lo - rayReach, glm::vec3(0.0f)))) / kBlockSize,
                   glm::ivec3(0), nb - 1);
    const glm::ivec3 hi = glm::clamp(glm::ivec3(glm::ceil(glm::min(bp.hi + rayReach, in.last))) / kBlockSize,
                                     glm::ivec3(0), nb - 1);
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
          const int q = py.blockIndex({x, y, z});
          if (!plan.reconstructed[q]) (*rays)[q] = 1;
        }
    bp = BlockPlan();
  }
  return pieces;
}

// Row order (z, y, x), then join runs that continue each other (same stride: blocks of one level), into
// plan.runs and plan.segments. Sorted as integer keys (floats mapped to order-preserving integers; ties keep
// the block order).
void joinRuns(const std::vector<Piece>& pieces, PackedLAOPlan& plan) {
  auto ordered = [](float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, sizeof u);
    return u & 0x80000000u ? ~u : u | 0x80000000u;
  };
  std::vector<std::array<std::uint32_t, 4>> order(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const glm::vec3& q = pieces[i].run.start;
    order[i] = {ordered(q.z), ordered(q.y), ordered(q.x), static_cast<std::uint32_t>(i)};
  }
  std::sort(order.begin(), order.end());
  plan.runs.reserve(pieces.size());
  plan.segments.reserve(pieces.size());
  for (const auto& o : order) {
    const Piece& piece = pieces[o[3]];
    plan.segments.emplace_back(piece.slot, piece.run.count);
    LAOReference::Run* last = plan.runs.empty() ? nullptr : &plan.runs.back();
    if (last && last->stride == piece.run.stride && last->start.y == piece.run.start.y &&
        last->start.z == piece.run.start.z &&
        last->start.x + static_cast<float>(last->count * last->stride) == piece.run.start.x)
      last->count += piece.run.count;
    else
      plan.runs.push_back(piece.run); // offsets: set by the engine
  }
}

} // namespace

PackedLAOPlan planPackedLAO(const PackedVolume& pv, const VolumeProperty& vp, const LAOSetup& setup,
                            LightLOD lightLOD) {
  const BlockPyramid& py = pv.pyramid();
  const Geometry& g = py.geometry();
  const glm::ivec3 d = g.dims;
  const int blocks = py.blockCount();
  PackedLAOPlan plan;
  plan.field = PaddedField(g, setup.range);
  const std::size_t px = static_cast<std::size_t>(d.x) + 2, pxy = px * (static_cast<std::size_t>(d.y) + 2);
  std::int16_t* origin = plan.field.data() + plan.field.index(0, 0, 0);
  const HUClasses hu(vp, setup);

  const std::vector<std::uint8_t> traced = tracedBlocks(pv, hu);
  // The visibility windows reach at most 17 voxels past a block: the field of its neighbours. Octants that
  // can only hold inert values (no opacity, depth or emission) need no blend: any of those values will do.
  const std::function<bool(int, int)> inert = [&](int lo, int hi) { return !hu.anyActive(lo, hi); };
  plan.reconstructed = dilate(py, traced, glm::ivec3(1));
  pv.reconstructBlocks(plan.reconstructed, origin, px, pxy, inert);

  std::vector<int> tracedList;
  for (int b = 0; b < blocks; ++b)
    if (traced[b]) tracedList.push_back(b);
  std::vector<int> itemOf(blocks, -1);
  for (std::size_t i = 0; i < tracedList.size(); ++i) itemOf[tracedList[i]] = static_cast<int>(i);
  const std::vector<std::uint8_t> coarse = lightLODBlocks(pv, setup, lightLOD);
  const std::size_t atlasTexels = pv.atlas().size();
  std::vector<std::size_t> gridBase(tracedList.size(), 0); // light LOD: first grid slot of the block
  std::size_t grids = 0;
  for (std::size_t i = 0; i < tracedList.size(); ++i)
    if (coarse[tracedList[i]]) gridBase[i] = atlasTexels + blocks + kGrid * kGrid * kGrid * grids++;

  const PlanInputs in{pv, setup, hu, origin, px, pxy, coarse, atlasTexels, pv.atlasSize(), glm::vec3(d - 1)};
  std::vector<BlockPlan> perBlock(tracedList.size());
  parallelFor(static_cast<long>(tracedList.size()), defaultThreadCount(), nullptr,
              [&](long item) { perBlock[item] = planBlock(in, tracedList[item]); });
  addGridRuns(py, tracedList, itemOf, coarse, gridBase, perBlock);

  std::vector<std::uint8_t> rays(blocks, 0);
  joinRuns(collectPieces(in, tracedList, itemOf, gridBase, perBlock, plan, &rays), plan);
  plan.gridPoints = static_cast<std::size_t>(kGrid) * kGrid * kGrid * grids;
  pv.reconstructBlocks(rays, origin, px, pxy, inert);
  for (int b = 0; b < blocks; ++b) plan.reconstructed[b] |= rays[b];
  plan.field.replicateBorder();
  return plan;
}

} // namespace lao
