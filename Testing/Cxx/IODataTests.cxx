// LAOIO on the real CT series in ../shared/data/ct (label "data"); skipped when that folder is absent.
#include "LAOIO/DicomSeriesReader.h"
#include "LAOIO/VolumeIO.h"

#include <gtest/gtest.h>
#include <itkGDCMImageIO.h>

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using namespace lao;

namespace {

std::string ctFolder(const std::string& name) {
  return (fs::path(LAO_SHARED_DATA) / "ct" / name).string();
}

#define REQUIRE_FOLDER(folder)                                                                               \
  if (!fs::is_directory(folder))                                                                             \
  GTEST_SKIP() << "shared CT data not found at '" << (folder)                                                \
               << "' (set the CMake cache variable LAO_SHARED_DATA)"

// ImagePositionPatient z and InstanceNumber of one file, straight from its header.
std::pair<double, int> zAndInstance(const std::string& file) {
  auto io = itk::GDCMImageIO::New();
  io->SetFileName(file);
  io->ReadImageInformation();
  std::string ipp, instance;
  io->GetValueFromTag("0020|0032", ipp);
  io->GetValueFromTag("0020|0013", instance);
  double x, y, z;
  std::sscanf(ipp.c_str(), "%lf\\%lf\\%lf", &x, &y, &z);
  return {z, std::atoi(instance.c_str())};
}

} // namespace

TEST(PancreasCT, LoadsWithExpectedGeometry) {
  const std::string folder = ctFolder("pancreas_ct_cb_001");
  REQUIRE_FOLDER(folder);
  const LoadedVolume v = readVolume(folder);
  const Geometry& g = v.volume.geometry;
  EXPECT_EQ(g.dims, glm::ivec3(512, 512, 134));
  EXPECT_NEAR(g.spacing.x, 1.07421875, 1e-3);
  EXPECT_NEAR(g.spacing.y, 1.07421875, 1e-3);
  EXPECT_NEAR(g.spacing.z, 3.0, 1e-3);
  EXPECT_NEAR(g.direction[2][2], 1.0, 1e-6); // axial: k runs towards +z (superior)
  EXPECT_EQ(v.modality, "CT");
  EXPECT_EQ(v.seriesUid, "1.3.6.1.4.1.14519.5.2.1.302382790855582445722435410442490497846");
  EXPECT_TRUE(v.warnings.empty()) << v.warnings.front();
}

TEST(PancreasCT, ValuesAreHU) {
  const std::string folder = ctFolder("pancreas_ct_cb_001");
  REQUIRE_FOLDER(folder);
  const LoadedVolume v = readVolume(folder);
  const auto [lo, hi] = std::minmax_element(v.volume.voxels.begin(), v.volume.voxels.end());
  EXPECT_GE(*lo, -1100);
  EXPECT_LE(*lo, -900); // RescaleIntercept -1000 applied to uint16 data
  EXPECT_LE(*hi, 3100);
  EXPECT_GT(*hi, 1000); // bone / contrast
  RecordProperty("minHU", *lo);
  RecordProperty("maxHU", *hi);
}

TEST(PancreasCT, FirstSliceIsLowestZNotInstanceNumberOne) {
  const std::string folder = ctFolder("pancreas_ct_cb_001");
  REQUIRE_FOLDER(folder);
  const auto series = listDicomSeries(folder);
  ASSERT_EQ(series.size(), 1u);
  const auto& files = series[0].files;
  ASSERT_EQ(files.size(), 134u);
  double lowest = 1e300;
  for (const std::string& f : files) lowest = std::min(lowest, zAndInstance(f).first);
  const auto [firstZ, firstInstance] = zAndInstance(files.front());
  EXPECT_DOUBLE_EQ(firstZ, lowest);
  EXPECT_NE(firstInstance, 1); // SOURCE.txt: InstanceNumber 1 is the highest z
  EXPECT_EQ(zAndInstance(files.back()).second, 1);
  EXPECT_NEAR(readVolume(folder).volume.geometry.origin.z, lowest, 1e-4);
}

TEST(HeadCT, LoadsWithExpectedGeometry) {
  const std::string folder = ctFolder("slicer_ctheadaxial_64");
  REQUIRE_FOLDER(folder);
  const LoadedVolume v = readVolume(folder);
  const Geometry& g = v.volume.geometry;
  EXPECT_EQ(g.dims, glm::ivec3(64, 64, 93));
  EXPECT_NEAR(g.spacing.x, 3.2, 1e-3);
  EXPECT_NEAR(g.spacing.y, 3.2, 1e-3);
  EXPECT_NEAR(g.spacing.z, 1.5, 1e-3);
  EXPECT_NEAR(g.origin.z, 0.0, 1e-3); // SOURCE.txt: z = 0 .. 138
}

TEST(HeadCT, FileNameOrderDoesNotMatter) {
  // CTHead10.dcm sorts before CTHead2.dcm by name; positions must still come out monotonic.
  const std::string folder = ctFolder("slicer_ctheadaxial_64");
  REQUIRE_FOLDER(folder);
  const auto series = listDicomSeries(folder);
  ASSERT_EQ(series.size(), 1u);
  double previous = -1e300;
  for (const std::string& f : series[0].files) {
    const double z = zAndInstance(f).first;
    EXPECT_GT(z, previous) << f;
    previous = z;
  }
}

TEST(HeadCT, RoundTripsThroughNrrd) {
  const std::string folder = ctFolder("slicer_ctheadaxial_64");
  REQUIRE_FOLDER(folder);
  const LoadedVolume v = readVolume(folder);
  const fs::path out = fs::temp_directory_path() / cat("laoio-data-head-", ::getpid(), ".nrrd");
  writeVolume(v.volume, out.string());
  const LoadedVolume back = readVolume(out.string());
  fs::remove(out);
  EXPECT_TRUE(back.volume.geometry.sameGrid(v.volume.geometry, 1e-4));
  EXPECT_EQ(back.volume.voxels, v.volume.voxels);
}
