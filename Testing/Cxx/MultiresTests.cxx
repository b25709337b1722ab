// Flat multiresolution blocking: pyramid, TF-driven LOD under a budget, packing and indices, interblock
// interpolation (docs/METHOD.md, "Multiresolution").
#include "LAOCore/BlockPyramid.h"
#include "LAOCore/LODSelection.h"
#include "LAOCore/PackedVolume.h"
#include "LAOCore/Sampling.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <numeric>
#include <random>

using namespace lao;
using namespace lao::multires;

namespace {
// Smooth field with structure at several scales; 37 x 29 x 21 voxels so edge blocks are partial.
Volume smoothVolume() {
  Geometry g;
  g.dims = {37, 29, 21};
  return test::makeVolume(g, [](const glm::dvec3& p) {
    return 400.0 * std::sin(p.x * 0.21) * std::cos(p.y * 0.17) + 300.0 * std::sin(p.z * 0.25 + p.x * 0.05);
  });
}
std::vector<std::uint8_t> randomLevels(const BlockPyramid& py, unsigned seed, bool allowEmpty) {
  std::mt19937 rng(seed);
  std::vector<std::uint8_t> l(py.blockCount());
  for (auto& x : l) {
    const int r = static_cast<int>(rng() % (allowEmpty ? 4 : 3));
    x = static_cast<std::uint8_t>(r == 3 ? kEmptyLevel : r);
  }
  return l;
}
std::size_t atlasIndex(const PackedVolume& pv, const glm::ivec3& t) {
  const glm::ivec3 a = pv.atlasSize();
  return (static_cast<std::size_t>(t.z) * a.y + t.y) * a.x + t.x;
}
} // namespace

TEST(BlockPyramid, LevelsAreMeansAndStatsCoverRealVoxels) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  EXPECT_EQ(py.blockCounts(), glm::ivec3(3, 2, 2));
  for (int b = 0; b < py.blockCount(); ++b) {
    const glm::ivec3 bc = py.blockCoord(b);
    std::int16_t full[4096];
    py.copyLevel(b, 0, full);
    int lo = 32767, hi = -32768, count = 0;
    double sum = 0.0;
    for (int z = 0; z < 16; ++z)
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          const glm::ivec3 q = bc * 16 + glm::ivec3(x, y, z);
          const glm::ivec3 c = glm::min(q, v.dims() - 1); // logical padding repeats the edge
          const int h = v.at(c.x, c.y, c.z);
          sum += h;
          if (q == c) lo = std::min(lo, h), hi = std::max(hi, h), ++count;
          EXPECT_EQ(full[(z * 16 + y) * 16 + x], h);
        }
    EXPECT_EQ(py.minimum(b), lo);
    EXPECT_EQ(py.maximum(b), hi);
    EXPECT_EQ(py.voxelCount(b), count);
    EXPECT_NEAR(py.level(b, 4)[0], sum / 4096.0, 2.0); // mean of means, rounded at each level
    // Every level's copy is its stored samples; level 0 is the volume itself, never stored.
    std::int16_t copy[512];
    py.copyLevel(b, 1, copy);
    EXPECT_TRUE(std::equal(copy, copy + 512, py.level(b, 1)));
  }
  EXPECT_THROW(py.level(0, 0), Error);
}

// Uniform blocks (one HU throughout, as air or padding) share their samples and histograms: each level
// holds that HU, and each joint histogram counts every real voxel in bin (0, 0), as the general
// computation gives for a block whose [min, max] is one value; the other blocks keep their own.
TEST(BlockPyramid, UniformBlocksShareTheirSamplesAndHistograms) {
  // 40 x 36 x 20: uniform air blocks, uniform edge blocks of several voxel counts, and a varying corner.
  Geometry g;
  g.dims = {40, 36, 20};
  const Volume v = test::makeVolume(g, [](const glm::dvec3& p) {
    return p.x < 10 && p.y < 10 && p.z < 10 ? 100.0 * std::sin(p.x + 2 * p.y + 3 * p.z) : -1000.0;
  });
  const BlockPyramid py(v);
  int uniform = 0, varying = 0;
  for (int b = 0; b < py.blockCount(); ++b) {
    if (py.minimum(b) != py.maximum(b)) {
      ++varying;
      continue;
    }
    ++uniform;
    for (int l = 1; l < kLevels; ++l) {
      const int n = samplesPerEdge(l);
      const std::int16_t* s = py.level(b, l);
      EXPECT_TRUE(std::all_of(s, s + n * n * n, [&](std::int16_t h) { return h == py.minimum(b); })) << b;
      const std::uint16_t* j = py.jointHistogram(b, l);
      EXPECT_EQ(j[0], py.voxelCount(b)) << b;
      EXPECT_EQ(std::accumulate(j, j + kHistogramBins * kHistogramBins, 0), py.voxelCount(b)) << b;
    }
  }
  EXPECT_GT(uniform, 4);
  EXPECT_GE(varying, 1);
  // The shared copies cost nothing per block: far less than 585 samples and 4 histograms a block.
  EXPECT_LT(py.bytes(), static_cast<std::size_t>(py.blockCount()) * (585 * 2 + 4 * 256 * 2) / 2);
}

TEST(Packing, FullLODReproducesVoxelsExactly) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 0));
  for (int k = 0; k < v.dims().z; ++k)
    for (int j = 0; j < v.dims().y; ++j)
      for (int i = 0; i < v.dims().x; ++i) {
        const glm::ivec3 q(i, j, k), b = q / 16;
        const glm::ivec3 t = pv.atlasOffset(py.blockIndex(b)) + q - b * 16;
        ASSERT_EQ(pv.atlas()[atlasIndex(pv, t)], v.at(i, j, k)) << i << "," << j << "," << k;
      }
}

TEST(Packing, ForwardAndReverseIndicesRoundTrip) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto levels = randomLevels(py, seed, true);
    const PackedVolume pv(py, levels);
    std::size_t used = 0;
    for (int b = 0; b < py.blockCount(); ++b) {
      ASSERT_EQ(pv.level(b), levels[b]);
      if (pv.empty(b)) continue;
      const int n = samplesPerEdge(levels[b]);
      used += static_cast<std::size_t>(n) * n * n;
      std::int16_t samples[4096];
      py.copyLevel(b, levels[b], samples);
      // Every texel of the block maps back to this block and to the centre of the voxels it averages.
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            const glm::ivec3 t = pv.atlasOffset(b) + glm::ivec3(x, y, z);
            glm::vec3 p;
            int back = -1;
            ASSERT_TRUE(pv.texelPosition(t, &p, &back));
            EXPECT_EQ(back, b);
            const float f = 16.0f / n;
            EXPECT_EQ(p, glm::vec3(py.blockCoord(b) * 16) + (glm::vec3(x, y, z) + 0.5f) * f - 0.5f);
            EXPECT_EQ(pv.atlas()[atlasIndex(pv, t)], samples[(z * n + y) * n + x]);
          }
    }
    // Cells not claimed by a block are marked unused, and blocks never overlap.
    std::size_t claimed = 0;
    for (const auto& e : pv.reverseIndex()) claimed += e[3] != LAO_UNUSED_CELL;
    EXPECT_EQ(claimed * kCellSize * kCellSize * kCellSize, used) << "seed " << seed;
  }
}

TEST(LODSelection, EmptyBlocksAreExactlyThoseWithZeroOpacityOverTheirRange) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  VolumeProperty vp = test::stepOpacity(250.0, 100.0); // visible above 250 HU only
  const LAOParameters p;
  const LODSelection s = selectLOD(py, vp, p, {});
  int empty = 0;
  for (int b = 0; b < py.blockCount(); ++b) {
    bool anyVisible = false;
    for (int h = py.minimum(b); h <= py.maximum(b); ++h)
      anyVisible = anyVisible || vp.scalarOpacity.evaluate(h) > 0.0;
    EXPECT_EQ(isEmptyLevel(s.level[b]), !anyVisible) << "block " << b;
    empty += !anyVisible;
  }
  EXPECT_GT(empty, 0);
  EXPECT_LT(empty, py.blockCount());
  EXPECT_EQ(s.histogram[kLevels], empty);
}

TEST(LODSelection, AbsorptionAndEmissionKeepBlocksTheMainTFHides) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  const VolumeProperty vp = test::constantOpacity(0.0); // nothing rendered
  LAOParameters p;
  EXPECT_EQ(selectLOD(py, vp, p, {}).histogram[kLevels], py.blockCount());
  p.absorption.enabled = true;
  p.absorption.opacity.points = {{-4000, 0.1}, {4000, 0.1}};
  EXPECT_EQ(selectLOD(py, vp, p, {}).histogram[kLevels], 0);
}

TEST(LODSelection, BudgetIsNeverExceededAndLimitsHold) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  const VolumeProperty vp = test::stepOpacity(-200.0, 600.0);
  const LODSelection full = selectLOD(py, vp, LAOParameters(), {});
  EXPECT_EQ(full.histogram[0], py.blockCount() - full.histogram[kLevels]); // no budget: all at level 0
  for (double fraction : {0.9, 0.5, 0.25, 0.1}) {
    LODSettings st;
    st.budgetBytes = static_cast<std::size_t>(fraction * full.bytes);
    LODSelection s;
    try {
      s = selectLOD(py, vp, LAOParameters(), st);
    } catch (const Error& e) { // only when even 4^3 everywhere does not fit
      EXPECT_NE(std::string(e.what()).find("below the minimum"), std::string::npos) << e.what();
      continue;
    }
    EXPECT_LE(s.bytes, st.budgetBytes) << fraction;
    EXPECT_GE(s.reduction, 1.0 / fraction - 1e-9);
    for (auto l : s.level) EXPECT_TRUE(isEmptyLevel(l) || l <= kCoarsestNonEmpty);
  }
  LODSettings coarse;
  coarse.minLevel = 1;
  for (auto l : selectLOD(py, vp, LAOParameters(), coarse).level) EXPECT_TRUE(isEmptyLevel(l) || l >= 1);
  coarse.maxLevel = 3;
  EXPECT_THROW(coarse.validate(), Error);
}

// Under a tight budget the block with high TF-domain variation is refined first; a uniform block stays
// coarse.
TEST(LODSelection, TFDomainVariationGetsPriority) {
  Geometry g;
  g.dims = {48, 16, 16};
  std::mt19937 rng(7);
  Volume v(g);
  for (int k = 0; k < 16; ++k)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 48; ++i)
        v.at(i, j, k) = i < 16
                            ? static_cast<std::int16_t>(rng() % 2 ? 800 : -800) // speckle across the TF edge
                        : i < 32 ? std::int16_t(500)                            // uniform, visible
                                 : static_cast<std::int16_t>(300 + 10 * i);     // smooth ramp
  const BlockPyramid py(v);
  const VolumeProperty vp = test::stepOpacity(0.0, 100.0);
  LODSettings st;
  st.budgetBytes = (3 * 64 + (512 - 64)) * LODSettings::kBytesPerTexel; // room to refine one block to 8^3
  const LODSelection s = selectLOD(py, vp, LAOParameters(), st);
  EXPECT_EQ(s.level[0], 1);
  EXPECT_EQ(s.level[1], 2);
  EXPECT_EQ(s.level[2], 2);
  EXPECT_GT(s.error, 0.0);
}

TEST(InterblockInterpolation, EqualsTrilinearAtFullLOD) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  const PackedVolume pv(py, std::vector<std::uint8_t>(py.blockCount(), 0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int n = 0; n < 20000; ++n) {
    const glm::vec3 p(u(rng) * 36, u(rng) * 28, u(rng) * 20);
    ASSERT_NEAR(pv.sample(p), (trilinear<std::int16_t, float>(v, p)), 1e-2)
        << p.x << "," << p.y << "," << p.z;
  }
}

// Mixed levels: the field stays continuous across every block face. Along lines sampled every 0.01 voxel
// consecutive values may differ by the field's own slope (at most ~110 HU per voxel: 1.1 HU per step,
// measured 1.09) plus the steepening of a coarse block's ramp across a narrow gap; bound 3 HU per step.
// A jump between levels (no ramp) would be tens of HU.
TEST(InterblockInterpolation, ContinuousAcrossBlockFacesBetweenLevels) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  for (unsigned seed = 11; seed <= 13; ++seed) {
    const PackedVolume pv(py, randomLevels(py, seed, true));
    double worst = 0.0;
    for (int line = 0; line < 60; ++line) {
      const float y = 0.37f * line, z = 0.29f * line;
      for (int axis = 0; axis < 3; ++axis) {
        float prev = 0.0f;
        for (int i = 0; i <= 3600; ++i) {
          glm::vec3 p(y, z, 0.5f * y);
          p[axis] = 0.01f * i;
          const float s = pv.sample(p);
          if (i > 0) worst = std::max(worst, static_cast<double>(std::abs(s - prev)));
          prev = s;
        }
      }
    }
    EXPECT_LT(worst, 3.0) << "seed " << seed;
  }
}

// The octant-tabulated reconstruction is the blend evaluated at every voxel.
TEST(InterblockInterpolation, ReconstructionEqualsSamplingAtVoxels) {
  const Volume v = smoothVolume();
  const BlockPyramid py(v);
  for (unsigned seed = 21; seed <= 23; ++seed) {
    std::vector<std::uint8_t> levels = randomLevels(py, seed, true);
    levels[1] = static_cast<std::uint8_t>(kEmptyFlag | 2); // an empty block stored at 4^3 as well
    const PackedVolume pv(py, levels);
    const Volume r = pv.reconstruct();
    double worst = 0.0;
    for (int k = 0; k < v.dims().z; ++k)
      for (int j = 0; j < v.dims().y; ++j)
        for (int i = 0; i < v.dims().x; ++i)
          worst =
              std::max(worst, std::abs(r.at(i, j, k) - static_cast<double>(pv.sample(glm::vec3(i, j, k)))));
    EXPECT_LE(worst, 0.5 + 1e-3) << "seed " << seed; // int16 rounding only
  }
}

// Partial reconstruction (the LAO fast path): the masked blocks get exactly the full reconstruction, the
// others stay untouched; an octant the caller calls inert may be filled instead, but only with a value of
// the inert set where the blend would have given one too.
TEST(InterblockInterpolation, PartialReconstructionFillsOnlyMaskedBlocks) {
  Volume v = smoothVolume();
  for (int k = 0; k < v.dims().z; ++k) // a low region (air-like) over the first blocks along x
    for (int j = 0; j < v.dims().y; ++j)
      for (int i = 0; i < 20; ++i) v.at(i, j, k) = static_cast<std::int16_t>(v.at(i, j, k) / 4 - 1000);
  const BlockPyramid py(v);
  const PackedVolume pv(py, randomLevels(py, 31, true));
  const Volume full = pv.reconstruct();
  std::vector<std::uint8_t> mask(py.blockCount(), 0);
  for (int b = 0; b < py.blockCount(); b += 2) mask[b] = 1;
  const glm::ivec3 d = v.dims();
  const auto blockOf = [&](int i, int j, int k) { return py.blockIndex(glm::ivec3(i, j, k) / kBlockSize); };
  const auto inertSet = [](int lo, int hi) { return hi <= -150; }; // say: values up to -150 look alike
  for (bool useInert : {false, true}) {
    std::vector<std::int16_t> out(v.voxels.size(), 12345);
    const std::function<bool(int, int)> inert = useInert ? std::function<bool(int, int)>(inertSet) : nullptr;
    pv.reconstructBlocks(mask, out.data(), static_cast<std::size_t>(d.x), static_cast<std::size_t>(d.x) * d.y,
                         inert);
    long filled = 0;
    for (int k = 0; k < d.z; ++k)
      for (int j = 0; j < d.y; ++j)
        for (int i = 0; i < d.x; ++i) {
          const std::int16_t got = out[v.index(i, j, k)], want = full.at(i, j, k);
          if (!mask[blockOf(i, j, k)]) {
            ASSERT_EQ(got, 12345) << "voxel " << i << "," << j << "," << k << " outside the mask was written";
          } else if (got != want) {
            ASSERT_TRUE(useInert) << "voxel " << i << "," << j << "," << k;
            ASSERT_TRUE(got <= -150 && want <= -150) << "voxel " << i << "," << j << "," << k;
            ++filled;
          }
        }
    if (useInert) {
      EXPECT_GT(filled, 0) << "no octant was inert: the case is not exercised";
    }
  }
}
