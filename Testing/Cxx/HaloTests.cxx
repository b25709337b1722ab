// LAO on a piece grown by its halo equals the whole volume's LAO on the piece's own voxels (Halo.h): what a
// distributed rank relies on.
#include "LAOCore/Halo.h"
#include "LAOCore/LAOReference.h"
#include "LAOCore/Phantom.h"
#include "TestVolumes.h"

#include <gtest/gtest.h>

using namespace lao;

namespace {
LAOParameters params() {
  LAOParameters p;
  p.radius = 14.0;
  p.offset = 0.5;
  return p;
}

LightVolume lightOf(const Volume& v, const LAOParameters& p) {
  LAOReference lao(v, test::boneTF(), p);
  lao.computeAll();
  return lao.result();
}

// The largest difference over box's voxels between the piece's light (box grown by `halo`) and the whole's.
double pieceError(const Volume& v, const LightVolume& whole, const IndexBox& box, const glm::ivec3& halo,
                  const LAOParameters& p) {
  const IndexBox all{glm::ivec3(0), v.geometry.dims - glm::ivec3(1)};
  const IndexBox grown = box.grown(halo, all);
  const LightVolume piece = extractBox(lightOf(extractBox(v, grown), p), grown, box);
  const LightVolume ref = extractBox(whole, all, box);
  double worst = 0.0;
  for (std::size_t n = 0; n < ref.voxels.size(); ++n)
    for (int c = 0; c < 3; ++c)
      worst = std::max(worst, static_cast<double>(std::abs(piece.voxels[n][c] - ref.voxels[n][c])));
  return worst;
}
} // namespace

TEST(Halo, CoversTheRadiusAndTheTrilinearCell) {
  Geometry g = test::cube(8, {0.5, 0.8, 2.0});
  LAOParameters p = params();
  EXPECT_EQ(haloVoxels(g, p), glm::ivec3(29, 19, 8)); // ceil(14 / 0.5) + 1, ceil(17.5) + 1, 7 + 1
}

TEST(Halo, APieceGrownByItsHaloLightsItsVoxelsAsTheWholeVolume) {
  Volume v = makeHeadPhantom(glm::ivec3(40, 36, 32));
  const LAOParameters p = params();
  const LightVolume whole = lightOf(v, p);
  const glm::ivec3 halo = haloVoxels(v.geometry, p);
  // Pieces in the interior and at faces, cut along each axis as VTK's extent translator does.
  for (const IndexBox box : {IndexBox{{0, 0, 0}, {39, 35, 15}}, IndexBox{{0, 0, 16}, {39, 35, 31}},
                             IndexBox{{10, 9, 8}, {29, 26, 23}}, IndexBox{{20, 0, 0}, {39, 17, 31}}}) {
    SCOPED_TRACE(testing::Message() << "piece " << box.lo.x << "," << box.lo.y << "," << box.lo.z);
    EXPECT_LE(pieceError(v, whole, box, halo, p), 1e-6);

    // The negative control: without its halo the piece's light is wrong near the cut.
    EXPECT_GT(pieceError(v, whole, box, glm::ivec3(0), p), 1e-3);
  }
}

TEST(Halo, LightingOnlyTheOwnVoxelsGivesTheSameBitsAndTracesFewer) {
  Volume v = makeHeadPhantom(glm::ivec3(40, 36, 32));
  const LAOParameters p = params();
  const IndexBox all{glm::ivec3(0), v.geometry.dims - glm::ivec3(1)};
  const IndexBox own{{0, 0, 16}, {39, 35, 31}};
  const IndexBox grown = own.grown(haloVoxels(v.geometry, p), all);
  const Volume piece = extractBox(v, grown);
  LAOReference every(piece, test::boneTF(), p), mine(piece, test::boneTF(), p);
  mine.lightOnly(own.lo - grown.lo, own.hi - grown.lo);
  every.computeAll();
  mine.computeAll();
  EXPECT_LT(mine.tracedPoints(), every.tracedPoints());
  EXPECT_GT(mine.tracedPoints(), 0u);
  // The row kernel's arithmetic does not depend on where a run starts: the own voxels' light is the same
  // bits.
  EXPECT_EQ(extractBox(mine.result(), grown, own).voxels, extractBox(every.result(), grown, own).voxels);
  // Outside the box nothing is lit: light 1.
  EXPECT_EQ(mine.result().at(0, 0, 0), glm::vec3(1.0f));
  EXPECT_THROW(mine.lightOnly(own.lo, own.hi), Error);
}
