#include "LAOCore/LightRegion.h"

#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LargeBuffer.h"
#include "LAOCore/Parallel.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lao {

BlockBounds::BlockBounds(const Volume& ct) {
  const glm::ivec3 d = ct.dims();
  blocks = (d + kBlock - 1) / kBlock;
  const std::size_t n = static_cast<std::size_t>(blocks.x) * blocks.y * blocks.z;
  lo.assign(n, std::numeric_limits<std::int16_t>::max());
  hi.assign(n, std::numeric_limits<std::int16_t>::min());
  // A block covers voxels [16 b, 16 b + 16] per axis: the far neighbour too, for the cells of its last
  // voxels.
  parallelFor(static_cast<long>(n), defaultThreadCount(), nullptr, [&](long b) {
    const glm::ivec3 v0 =
        kBlock * glm::ivec3(static_cast<int>(b % blocks.x), static_cast<int>(b / blocks.x % blocks.y),
                            static_cast<int>(b / (static_cast<long>(blocks.x) * blocks.y)));
    const glm::ivec3 v1 = glm::min(v0 + kBlock + 1, d);
    std::int16_t l = lo[b], h = hi[b];
    for (int z = v0.z; z < v1.z; ++z)
      for (int y = v0.y; y < v1.y; ++y) {
        const std::int16_t* row = &ct.voxels[ct.index(0, y, z)];
        for (int x = v0.x; x < v1.x; ++x) l = std::min(l, row[x]), h = std::max(h, row[x]);
      }
    lo[b] = l;
    hi[b] = h;
  });
}

double regionReach(const LAOSetup& s) {
  const glm::dvec3 sp = s.geometry.spacing;
  return s.radius + 1.5 * (sp.x + sp.y + sp.z) + 1e-3; // + float slack of the index-space planes
}

std::size_t regionCount(const RegionMask& region) {
  return static_cast<std::size_t>(std::count(region.begin(), region.end(), std::uint8_t(1)));
}

std::size_t addClipRegion(const LAOSetup& before, const LAOSetup& after, RegionMask& region) {
  return addClipRegion(before, after, 0.0, region);
}

std::size_t addClipRegion(const LAOSetup& before, const LAOSetup& after, double extra, RegionMask& region) {
  const std::vector<glm::vec4>&a = before.clipIndex, &b = after.clipIndex;
  if (a == b) return 0;
  const glm::ivec3 d = after.geometry.dims;
  // A voxel both states keep starts its rays at itself (reach R); another may start at its projection
  // onto the cut (regionReach). Segments are skipped with the larger reach.
  const double far = regionReach(after) + extra, near = after.radius + 1e-3 + extra;
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t n = std::max(a.size(), b.size());
  auto dist = [&](const std::vector<glm::vec4>& planes, std::size_t q, int i, int j, int k) {
    if (q >= planes.size()) return inf; // a plane only one set has: the other keeps everything
    const glm::vec4& c = planes[q];
    return static_cast<double>(c.x) * i + static_cast<double>(c.y) * j + static_cast<double>(c.z) * k + c.w;
  };
  // The ball of the reach meets the points classified differently unless, for every plane pair, it lies on
  // the same side of both planes, or both sets remove all of it. Tested with the margin m for a whole
  // segment of a row first (d is linear along it, changing by |c.x| a voxel), then per voxel.
  auto unchanged = [&](int i, int j, int k, double m, double D) {
    bool goneBefore = false, goneAfter = false, same = true;
    for (std::size_t q = 0; q < n; ++q) {
      const double ma = q < a.size() ? m * std::abs(a[q].x) : 0.0,
                   mb = q < b.size() ? m * std::abs(b[q].x) : 0.0;
      const double da = dist(a, q, i, j, k), db = dist(b, q, i, j, k);
      goneBefore = goneBefore || da <= -D - ma;
      goneAfter = goneAfter || db <= -D - mb;
      same = same && ((da >= D + ma && db >= D + mb) || (da <= -D - ma && db <= -D - mb));
    }
    return same || (goneBefore && goneAfter);
  };
  auto keptByBoth = [&](int i, int j, int k) { // with a margin for the kernel's float planes
    for (std::size_t q = 0; q < n; ++q)
      if (dist(a, q, i, j, k) < 1e-3 || dist(b, q, i, j, k) < 1e-3) return false;
    return true;
  };
  constexpr int kSegment = 16;
  std::atomic<std::size_t> added{0};
  parallelFor(static_cast<long>(d.y) * d.z, defaultThreadCount(), nullptr, [&](long row) {
    const int j = static_cast<int>(row % d.y), k = static_cast<int>(row / d.y);
    std::uint8_t* r = &region[(static_cast<std::size_t>(k) * d.y + j) * d.x];
    std::size_t local = 0;
    for (int i0 = 0; i0 < d.x; i0 += kSegment) {
      const int i1 = std::min(d.x, i0 + kSegment);
      if (unchanged((i0 + i1) / 2, j, k, 0.5 * (i1 - i0), far)) continue;
      for (int i = i0; i < i1; ++i)
        if (!r[i] && !unchanged(i, j, k, 0.0, far) && !(keptByBoth(i, j, k) && unchanged(i, j, k, 0.0, near)))
          r[i] = 1, ++local;
    }
    added += local;
  });
  return added;
}

namespace {
// Marks, along one axis, every voxel within r voxels of a marked one of `in`.
void dilateAxis(const RegionMask& in, RegionMask& out, const glm::ivec3& d, int axis, int r) {
  const std::size_t stride = axis == 0   ? 1
                             : axis == 1 ? static_cast<std::size_t>(d.x)
                                         : static_cast<std::size_t>(d.x) * d.y;
  const int len = d[axis];
  const long lines = static_cast<long>(static_cast<std::size_t>(d.x) * d.y * d.z / len);
  parallelFor(lines, defaultThreadCount(), nullptr, [&](long line) {
    std::size_t base; // the line's first voxel
    if (axis == 0)
      base = static_cast<std::size_t>(line) * d.x;
    else if (axis == 1)
      base = static_cast<std::size_t>(line / d.x) * d.x * d.y + static_cast<std::size_t>(line % d.x);
    else
      base = static_cast<std::size_t>(line);
    int last = -r - 1;
    for (int t = 0; t < len; ++t) { // the nearest mark at or before t
      if (in[base + t * stride]) last = t;
      out[base + t * stride] = t - last <= r;
    }
    int next = len + r + 1;
    for (int t = len - 1; t >= 0; --t) { // and after
      if (in[base + t * stride]) next = t;
      if (next - t <= r) out[base + t * stride] = 1;
    }
  });
}
} // namespace

namespace {
// Which HU intervals read a table entry that changed (linear interpolation: entry e changes (e - 1, e + 1)).
class ChangedEntries {
public:
  ChangedEntries(const LAOSetup& before, const LAOSetup& after)
      : base_(after.range.lo), entries_(static_cast<int>(after.halfT.size())), prefix_(entries_ + 1, 0) {
    for (int e = 0; e < entries_; ++e)
      prefix_[e + 1] =
          prefix_[e] + (before.halfT[e] != after.halfT[e] || before.emission[e] != after.emission[e]);
  }
  bool any() const { return prefix_[entries_] > 0; }
  bool meets(int lo, int hi) const { // a sample with HU in [lo, hi] reads a changed entry
    const int e0 = std::max(0, lo - base_ - 1), e1 = std::min(entries_ - 1, hi - base_ + 1);
    return e0 <= e1 && prefix_[e1 + 1] - prefix_[e0] > 0;
  }

private:
  int base_, entries_;
  std::vector<int> prefix_;
};

// region |= the seeds dilated by `reach` mm, as a box of whole voxels per axis (conservative).
std::size_t dilateInto(RegionMask& seeds, const Geometry& g, double reach, RegionMask& region) {
  RegionMask tmp;
  assignLarge(tmp, region.size(), std::uint8_t(0));
  const glm::ivec3 d = g.dims;
  dilateAxis(seeds, tmp, d, 0, static_cast<int>(std::ceil(reach / g.spacing.x)));
  dilateAxis(tmp, seeds, d, 1, static_cast<int>(std::ceil(reach / g.spacing.y)));
  dilateAxis(seeds, tmp, d, 2, static_cast<int>(std::ceil(reach / g.spacing.z)));
  std::size_t added = 0;
  for (std::size_t i = 0; i < region.size(); ++i)
    if (tmp[i] && !region[i]) region[i] = 1, ++added;
  return added;
}
} // namespace

std::size_t addTableRegion(const Volume& ct, const BlockBounds& bounds, const LAOSetup& before,
                           const LAOSetup& after, RegionMask& region) {
  const ChangedEntries changed(before, after);
  if (!changed.any()) return 0;
  auto meets = [&](int lo, int hi) { return changed.meets(lo, hi); };
  const glm::ivec3 d = ct.dims();
  RegionMask seeds;
  assignLarge(seeds, region.size(), std::uint8_t(0));
  const int B = BlockBounds::kBlock;
  const long nBlocks = static_cast<long>(bounds.lo.size());
  parallelFor(nBlocks, defaultThreadCount(), nullptr, [&](long b) {
    if (!meets(bounds.lo[b], bounds.hi[b])) return;
    const glm::ivec3 bi(static_cast<int>(b % bounds.blocks.x),
                        static_cast<int>(b / bounds.blocks.x % bounds.blocks.y),
                        static_cast<int>(b / (static_cast<long>(bounds.blocks.x) * bounds.blocks.y)));
    const glm::ivec3 v0 = bi * B, v1 = glm::min(v0 + B, d);
    for (int z = v0.z; z < v1.z; ++z)
      for (int y = v0.y; y < v1.y; ++y)
        for (int x = v0.x; x < v1.x; ++x) { // the cell from (x, y, z) to the next voxel on each axis
          int lo = ct.voxels[ct.index(x, y, z)], hi = lo;
          for (int c = 1; c < 8; ++c) {
            const int v =
                ct.voxels[ct.index(std::min(x + (c & 1), d.x - 1), std::min(y + (c >> 1 & 1), d.y - 1),
                                   std::min(z + (c >> 2), d.z - 1))];
            lo = std::min(lo, v), hi = std::max(hi, v);
          }
          if (meets(lo, hi)) seeds[ct.index(x, y, z)] = 1;
        }
  });
  // The reach plus the cell's diagonal.
  return dilateInto(seeds, after.geometry, regionReach(after) + glm::length(after.geometry.spacing), region);
}

std::size_t addBlockTableRegion(const BlockPyramid& py, const LAOSetup& before, const LAOSetup& after,
                                double extra, RegionMask& region) {
  const ChangedEntries changed(before, after);
  if (!changed.any()) return 0;
  const glm::ivec3 nb = py.blockCounts(), d = after.geometry.dims;
  const int B = multires::kBlockSize;
  RegionMask seeds;
  assignLarge(seeds, region.size(), std::uint8_t(0));
  parallelFor(py.blockCount(), defaultThreadCount(), nullptr, [&](long b) {
    const glm::ivec3 c = py.blockCoord(static_cast<int>(b));
    int lo = py.minimum(static_cast<int>(b)), hi = py.maximum(static_cast<int>(b));
    for (int z = std::max(0, c.z - 1); z <= std::min(nb.z - 1, c.z + 1); ++z)
      for (int y = std::max(0, c.y - 1); y <= std::min(nb.y - 1, c.y + 1); ++y)
        for (int x = std::max(0, c.x - 1); x <= std::min(nb.x - 1, c.x + 1); ++x) {
          const int n = py.blockIndex({x, y, z});
          lo = std::min<int>(lo, py.minimum(n)), hi = std::max<int>(hi, py.maximum(n));
        }
    if (!changed.meets(lo, hi)) return;
    const glm::ivec3 v0 = c * B, v1 = glm::min(v0 + B, d);
    for (int z = v0.z; z < v1.z; ++z)
      for (int y = v0.y; y < v1.y; ++y)
        std::fill_n(&seeds[(static_cast<std::size_t>(z) * d.y + y) * d.x + v0.x], v1.x - v0.x,
                    std::uint8_t(1));
  });
  return dilateInto(seeds, after.geometry, regionReach(after) + extra, region);
}

std::size_t addChangedVisibility(const std::vector<std::uint8_t>& before,
                                 const std::vector<std::uint8_t>& after, RegionMask& region) {
  std::size_t added = 0;
  for (std::size_t i = 0; i < region.size(); ++i)
    if (before[i] != after[i] && !region[i]) region[i] = 1, ++added;
  return added;
}

namespace {
// Whether the box [lo, hi] (index space) meets plane n.x + w = 0.
bool boxMeetsPlane(const glm::vec3& lo, const glm::vec3& hi, const glm::vec4& plane) {
  float mn = plane.w, mx = plane.w;
  for (int a = 0; a < 3; ++a) {
    const float u = plane[a] * lo[a], v = plane[a] * hi[a];
    mn += std::min(u, v);
    mx += std::max(u, v);
  }
  return mn <= 0.0f && mx >= 0.0f;
}

// Blocks holding a voxel of the region, or within one voxel of it (the texels look up the voxel below).
void seedBlocks(const RegionMask& region, const glm::ivec3& d, const glm::ivec3& nb,
                std::vector<std::uint8_t>& out) {
  auto range = [](int x, int n, int* b0, int* b1) {
    *b0 = std::max(0, (x - 1) / multires::kBlockSize);
    *b1 = std::min(n - 1, (x + 1) / multires::kBlockSize);
  };
  for (int z = 0; z < d.z; ++z)
    for (int y = 0; y < d.y; ++y) {
      const std::uint8_t* row = region.data() + (static_cast<std::size_t>(z) * d.y + y) * d.x;
      int z0, z1, y0, y1;
      range(z, nb.z, &z0, &z1);
      range(y, nb.y, &y0, &y1);
      for (int x = 0; x < d.x; ++x) {
        if (!row[x]) continue;
        int x0, x1;
        range(x, nb.x, &x0, &x1);
        for (int bz = z0; bz <= z1; ++bz)
          for (int by = y0; by <= y1; ++by)
            for (int bx = x0; bx <= x1; ++bx) out[(static_cast<std::size_t>(bz) * nb.y + by) * nb.x + bx] = 1;
      }
    }
}
} // namespace

std::vector<std::uint8_t> changedBlocks(const BlockPyramid& py, const LAOSetup& before, const LAOSetup& after,
                                        double removedReach) {
  const Geometry& g = after.geometry;
  const glm::ivec3 d = g.dims, nb = py.blockCounts();
  RegionMask region(g.voxelCount(), 0);
  const double extra = glm::length(g.spacing);
  addClipRegion(before, after, extra, region);
  addBlockTableRegion(py, before, after, extra, region);
  std::vector<std::uint8_t> seeded(static_cast<std::size_t>(py.blockCount()), 0);
  seedBlocks(region, d, nb, seeded);
  std::vector<std::uint8_t> out = seeded;
  const float reach = static_cast<float>(removedReach) + 1.0f;
  auto besidePlane = [&](const glm::ivec3& b, const std::vector<glm::vec4>& planes) {
    const glm::vec3 lo = glm::vec3(b * multires::kBlockSize) - 0.5f - reach,
                    hi = glm::vec3((b + 1) * multires::kBlockSize) - 0.5f + reach;
    for (const glm::vec4& p : planes)
      if (boxMeetsPlane(lo, hi, p)) return true;
    return false;
  };
  const bool clipChanged = before.clipIndex != after.clipIndex;
  for (int z = 0; z < nb.z; ++z)
    for (int y = 0; y < nb.y; ++y)
      for (int x = 0; x < nb.x; ++x) {
        const glm::ivec3 b(x, y, z);
        std::uint8_t& flag = out[static_cast<std::size_t>(py.blockIndex(b))];
        if (flag) continue;
        if (clipChanged && (besidePlane(b, before.clipIndex) || besidePlane(b, after.clipIndex))) {
          flag = 1;
          continue;
        }
        if (!besidePlane(b, after.clipIndex)) continue;
        for (int bz = std::max(0, z - 2); bz <= std::min(nb.z - 1, z + 2) && !flag; ++bz)
          for (int by = std::max(0, y - 2); by <= std::min(nb.y - 1, y + 2) && !flag; ++by)
            for (int bx = std::max(0, x - 2); bx <= std::min(nb.x - 1, x + 2) && !flag; ++bx)
              flag = seeded[static_cast<std::size_t>(py.blockIndex({bx, by, bz}))];
      }
  return out;
}

} // namespace lao
