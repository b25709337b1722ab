// LAOVTK adapters: volumes, Slicer's IJKToRAS and transfer functions against VTK's own evaluation.
// Needs no X server: only data objects, no rendering.
#include "LAOIO/Presets.h"
#include "LAOVTK/VTKAdapters.h"
#include "TestHelpers.h"

#include <vtkColorTransferFunction.h>
#include <vtkMatrix3x3.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace fs = std::filesystem;
using namespace lao;
using lao::test::errorOf;

namespace {

const glm::dmat3 kFlip(glm::dvec3(-1.0, 0.0, 0.0), glm::dvec3(0.0, -1.0, 0.0), glm::dvec3(0.0, 0.0, 1.0));
constexpr double kInf = std::numeric_limits<double>::infinity();

// Oblique (20 degrees about an arbitrary axis), anisotropic, off-origin, distinct voxel values.
Volume obliqueVolume() {
  Geometry g;
  g.dims = glm::ivec3(5, 4, 3);
  g.spacing = glm::dvec3(0.7, 0.9, 2.5);
  g.origin = glm::dvec3(-12.5, 30.25, 101.0);
  g.direction =
      glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::normalize(glm::dvec3(1, 2, 3))));
  Volume v(g);
  for (std::size_t n = 0; n < v.voxels.size(); ++n) v.voxels[n] = static_cast<std::int16_t>(13 * n - 700);
  return v;
}

void expectSameGeometry(const Geometry& a, const Geometry& b, double tol) {
  EXPECT_EQ(a.dims, b.dims);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(a.spacing[r], b.spacing[r], tol) << "spacing " << r;
    EXPECT_NEAR(a.origin[r], b.origin[r], tol) << "origin " << r;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.direction[c][r], b.direction[c][r], tol) << r << "," << c;
  }
}

template <int Type> vtkSmartPointer<vtkImageData> image(int nx, int ny, int comps = 1) {
  auto im = vtkSmartPointer<vtkImageData>::New();
  im->SetDimensions(nx, ny, 1);
  im->AllocateScalars(Type, comps);
  return im;
}

std::string presetsXml() {
  return (fs::path(LAO_SHARED_DATA) / "slicer" / "presets.xml").string();
}

double maxColorError(const ColorFunction& lao, vtkColorTransferFunction* vtk, const std::vector<double>& xs) {
  double err = 0.0;
  for (double x : xs) {
    double rgb[3];
    vtk->GetColor(x, rgb);
    const glm::dvec3 l = lao.evaluate(x);
    for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(rgb[c] - l[c]));
  }
  return err;
}

double maxScalarError(const ScalarFunction& lao, vtkPiecewiseFunction* vtk, const std::vector<double>& xs) {
  double err = 0.0;
  for (double x : xs) err = std::max(err, std::abs(vtk->GetValue(x) - lao.evaluate(x)));
  return err;
}

std::vector<double> linspace(double lo, double hi, int n) {
  std::vector<double> xs(n);
  for (int i = 0; i < n; ++i) xs[i] = lo + (hi - lo) * i / (n - 1);
  return xs;
}

} // namespace

TEST(ImageData, ObliqueAnisotropicVolumeRoundTrips) {
  const Volume v = obliqueVolume();
  ASSERT_GT(std::abs(v.geometry.direction[0][1]), 0.1); // really oblique
  const auto im = lao::vtk::toImageData(v);
  ASSERT_EQ(im->GetScalarType(), VTK_SHORT);
  ASSERT_EQ(im->GetNumberOfScalarComponents(), 1);
  // i fastest in both: a voxel read through VTK's own indexing is lao's.
  EXPECT_EQ(im->GetScalarComponentAsDouble(3, 2, 1, 0), v.at(3, 2, 1));

  const Volume back = lao::vtk::fromImageData(im);
  EXPECT_EQ(back.voxels, v.voxels);
  expectSameGeometry(back.geometry, v.geometry, 1e-12);

  double ras[3];
  im->TransformIndexToPhysicalPoint(3, 2, 1, ras);
  const glm::dvec3 expected = kFlip * v.geometry.indexToPhysical(glm::dvec3(3, 2, 1));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(ras[a], expected[a], 1e-12) << a;
}

TEST(ImageData, SlicerLayoutTakesGeometryFromIJKToRAS) {
  const Volume v = obliqueVolume();
  const auto m = lao::vtk::ijkToRAS(v.geometry);
  const double ijk[4] = {3, 2, 1, 1};
  double ras[4];
  m->MultiplyPoint(ijk, ras);
  const glm::dvec3 expected = kFlip * v.geometry.indexToPhysical(glm::dvec3(3, 2, 1));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(ras[a], expected[a], 1e-12) << a;
  EXPECT_EQ(ras[3], 1.0);
  expectSameGeometry(lao::vtk::geometryFromIJKToRAS(v.geometry.dims, m), v.geometry, 1e-12);

  // Slicer's volume nodes: image with spacing 1, origin 0, identity direction; geometry in IJKToRAS.
  const auto im = lao::vtk::toImageData(v);
  im->SetSpacing(1, 1, 1);
  im->SetOrigin(0, 0, 0);
  im->SetDirectionMatrix(1, 0, 0, 0, 1, 0, 0, 0, 1);
  const Volume back = lao::vtk::fromImageData(im, m);
  EXPECT_EQ(back.voxels, v.voxels);
  expectSameGeometry(back.geometry, v.geometry, 1e-12);
}

TEST(ImageData, VoxelZeroIsTheExtentStart) {
  auto im = vtkSmartPointer<vtkImageData>::New();
  im->SetExtent(2, 4, 0, 1, 0, 0);
  im->SetSpacing(2, 1, 1);
  im->AllocateScalars(VTK_SHORT, 1);
  const Volume v = lao::vtk::fromImageData(im);
  EXPECT_EQ(v.dims(), glm::ivec3(3, 2, 1));
  EXPECT_EQ(v.geometry.origin, glm::dvec3(-4.0, 0.0, 0.0)); // RAS (4,0,0) in LPS
}

TEST(IJKToRAS, RefusesShearZeroColumnAndProjection) {
  vtkNew<vtkMatrix4x4> shear;
  shear->SetElement(0, 1, 0.3);
  EXPECT_NE(errorOf([&] {
              lao::vtk::geometryFromIJKToRAS({2, 2, 2}, shear);
            }).find("not orthogonal"),
            std::string::npos);
  vtkNew<vtkMatrix4x4> flat;
  flat->SetElement(1, 1, 0.0);
  const std::string e = errorOf([&] { lao::vtk::geometryFromIJKToRAS({2, 2, 2}, flat); });
  EXPECT_NE(e.find("column 1"), std::string::npos) << e;
  EXPECT_NE(e.find("zero length"), std::string::npos) << e;
  vtkNew<vtkMatrix4x4> projective;
  projective->SetElement(3, 2, 0.5);
  EXPECT_NE(errorOf([&] {
              lao::vtk::geometryFromIJKToRAS({2, 2, 2}, projective);
            }).find("bottom row"),
            std::string::npos);
}

TEST(FromImageData, RoundsAndClampsOtherScalarTypes) {
  auto f = image<VTK_FLOAT>(6, 1);
  const float in[6] = {12.5f, -12.5f, 0.49f, -2.6f, 40000.7f, -1e9f};
  std::copy(in, in + 6, static_cast<float*>(f->GetScalarPointer()));
  EXPECT_EQ(lao::vtk::fromImageData(f).voxels, (std::vector<std::int16_t>{13, -13, 0, -3, 32767, -32768}));

  auto u8 = image<VTK_UNSIGNED_CHAR>(3, 1);
  const unsigned char b[3] = {0, 200, 255};
  std::copy(b, b + 3, static_cast<unsigned char*>(u8->GetScalarPointer()));
  EXPECT_EQ(lao::vtk::fromImageData(u8).voxels, (std::vector<std::int16_t>{0, 200, 255}));

  auto u16 = image<VTK_UNSIGNED_SHORT>(2, 1);
  static_cast<unsigned short*>(u16->GetScalarPointer())[0] = 65535;
  static_cast<unsigned short*>(u16->GetScalarPointer())[1] = 1000;
  EXPECT_EQ(lao::vtk::fromImageData(u16).voxels, (std::vector<std::int16_t>{32767, 1000}));

  auto nan = image<VTK_DOUBLE>(1, 1);
  static_cast<double*>(nan->GetScalarPointer())[0] = std::nan("");
  EXPECT_NE(errorOf([&] { lao::vtk::fromImageData(nan); }).find("NaN"), std::string::npos);
}

TEST(FromImageData, RefusesVectorsEmptyImagesAndOtherTypes) {
  const std::string e = errorOf([] { lao::vtk::fromImageData(image<VTK_SHORT>(2, 2, 3)); });
  EXPECT_NE(e.find("3 components"), std::string::npos) << e;
  EXPECT_NE(errorOf([] { lao::vtk::fromImageData(vtkSmartPointer<vtkImageData>::New()); }).find("empty"),
            std::string::npos);
  EXPECT_NE(errorOf([] { lao::vtk::fromImageData(image<VTK_UNSIGNED_INT>(2, 2)); }).find("unsigned int"),
            std::string::npos);
}

TEST(LightVolume, ThreeComponentFloatOnTheVolumeGrid) {
  const Volume v = obliqueVolume();
  LightVolume light(v.geometry);
  for (std::size_t n = 0; n < light.voxels.size(); ++n) light.voxels[n] = glm::vec3(n, 0.5f * n, -1.0f * n);
  const auto im = lao::vtk::toImageData(light);
  const auto ref = lao::vtk::toImageData(v);
  ASSERT_EQ(im->GetScalarType(), VTK_FLOAT);
  ASSERT_EQ(im->GetNumberOfScalarComponents(), 3);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(im->GetScalarComponentAsFloat(4, 3, 2, c), light.at(4, 3, 2)[c]);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(im->GetOrigin()[a], ref->GetOrigin()[a]);
    EXPECT_EQ(im->GetSpacing()[a], ref->GetSpacing()[a]);
    for (int b = 0; b < 3; ++b)
      EXPECT_EQ(im->GetDirectionMatrix()->GetElement(a, b), ref->GetDirectionMatrix()->GetElement(a, b));
  }
}

// Every VolumeProperty of Slicer's presets.xml: exact round trip, and VTK evaluates as lao does.
TEST(TransferFunctions, SlicerPresetsRoundTripAndEvaluateAsInVTK) {
  if (!fs::is_regular_file(presetsXml()))
    GTEST_SKIP() << "3D Slicer presets.xml not found at '" << presetsXml()
                 << "' (set the CMake cache variable LAO_SHARED_DATA)";
  const std::vector<Preset> presets = readSlicerPresetsXml(presetsXml());
  ASSERT_FALSE(presets.empty());
  EXPECT_TRUE(
      std::any_of(presets.begin(), presets.end(), [](const Preset& p) { return p.name == "CT-AAA"; }));
  for (const Preset& p : presets) {
    SCOPED_TRACE(p.name);
    const ColorFunction& color = p.volumeProperty.color;
    const ScalarFunction& opacity = p.volumeProperty.scalarOpacity;
    vtkNew<vtkColorTransferFunction> ctf;
    vtkNew<vtkPiecewiseFunction> pwf;
    lao::vtk::toVTK(color, ctf);
    lao::vtk::toVTK(opacity, pwf);
    EXPECT_EQ(ctf->GetSize(), static_cast<int>(color.points.size()));
    EXPECT_EQ(pwf->GetSize(), static_cast<int>(opacity.points.size()));
    EXPECT_TRUE(lao::vtk::fromVTK(ctf.GetPointer()) == color);
    EXPECT_TRUE(lao::vtk::fromVTK(pwf.GetPointer()) == opacity);

    // 1000 values across and beyond each function's nodes, plus the nodes themselves (steps sit there).
    const auto around = [](double lo, double hi) {
      const double margin = 0.05 * (hi - lo) + 1.0;
      return linspace(lo - margin, hi + margin, 1000);
    };
    std::vector<double> xs = around(color.points.front().x, color.points.back().x);
    std::vector<double> xo = around(opacity.points.front().x, opacity.points.back().x);
    for (const ColorPoint& q : color.points) xs.push_back(q.x);
    for (const ScalarPoint& q : opacity.points) xo.push_back(q.x);
    EXPECT_LE(maxColorError(color, ctf, xs), 1e-12);
    EXPECT_LE(maxScalarError(opacity, pwf, xo), 1e-12);
  }
}

TEST(TransferFunctions, CurvedVTKIntervalsAreSampled) {
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->AddPoint(-100.0, 0.0, 0.25, 0.0); // the interval to 300 reaches 0.4 at a quarter
  pwf->AddPoint(300.0, 0.8);
  pwf->AddPoint(500.0, 0.2);
  const ScalarFunction s = lao::vtk::fromVTK(pwf.GetPointer());
  EXPECT_EQ(s.points.size(), 3u + 31u); // only the curved interval gains samples
  EXPECT_LE(maxScalarError(s, pwf, linspace(-200.0, 600.0, 500)), 1e-3);

  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0.0, 0.2, 1.0, 0.25, 0.3);
  ctf->AddRGBPoint(1000.0, 1.0, 0.8, 0.0);
  const ColorFunction c = lao::vtk::fromVTK(ctf.GetPointer());
  EXPECT_EQ(c.points.size(), 2u + 31u);
  // Sharpness bends the curve between samples: 32 per interval follow sharpness 0.3 to about 0.014.
  EXPECT_LE(maxColorError(c, ctf, linspace(-100.0, 1100.0, 500)), 0.02);
  // The 1:1 mapping would miss the curve by far more than that.
  const ColorFunction linear{{{0.0, {0.0, 0.2, 1.0}}, {1000.0, {1.0, 0.8, 0.0}}}};
  EXPECT_GT(maxColorError(linear, ctf, linspace(-100.0, 1100.0, 500)), 0.05);
}

TEST(TransferFunctions, DuplicateXStepsSurviveVTK) {
  const ColorFunction color{
      {{-100.0, {0, 0, 0}}, {200.0, {1, 0, 0}}, {200.0, {0, 0, 1}}, {600.0, {1, 1, 1}}}};
  const ScalarFunction opacity{{{0.0, 0.0}, {100.0, 0.2}, {100.0, 0.5}, {100.0, 0.9}, {400.0, 1.0}}};
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  lao::vtk::toVTK(color, ctf);
  lao::vtk::toVTK(opacity, pwf);
  ASSERT_EQ(ctf->GetSize(), 4); // nothing replaced
  ASSERT_EQ(pwf->GetSize(), 5);
  double node[6];
  ctf->GetNodeValue(1, node);
  EXPECT_EQ(node[0], std::nextafter(200.0, -kInf));
  EXPECT_TRUE(lao::vtk::fromVTK(ctf.GetPointer()) == color);
  EXPECT_TRUE(lao::vtk::fromVTK(pwf.GetPointer()) == opacity);

  // At the step the later point wins in both; just below it, the earlier.
  double rgb[3];
  ctf->GetColor(200.0, rgb);
  EXPECT_EQ(glm::dvec3(rgb[0], rgb[1], rgb[2]), color.evaluate(200.0));
  EXPECT_EQ(glm::dvec3(rgb[0], rgb[1], rgb[2]), glm::dvec3(0, 0, 1));
  // Three equal x: the hidden middle point takes the one double below the step in VTK.
  const double below = std::nextafter(100.0, -kInf);
  EXPECT_NEAR(pwf->GetValue(100.0), 0.9, 1e-15);
  EXPECT_NEAR(pwf->GetValue(below), 0.5, 1e-15);
  EXPECT_NEAR(pwf->GetValue(std::nextafter(below, -kInf)), 0.2, 1e-12);
  std::vector<double> xs = linspace(-200.0, 700.0, 500);
  xs.push_back(std::nextafter(200.0, -kInf));
  EXPECT_LE(maxColorError(color, ctf, xs), 1e-12);
  EXPECT_LE(maxScalarError(opacity, pwf, linspace(-50.0, 450.0, 500)), 1e-12);

  // 3D Slicer fills opacity with FillFromDataPointer, which keeps equal x in VTK: read back unchanged.
  double data[] = {0.0, 0.0, 100.0, 0.2, 100.0, 0.9, 400.0, 1.0};
  vtkNew<vtkPiecewiseFunction> filled;
  filled->FillFromDataPointer(4, data);
  ASSERT_EQ(filled->GetSize(), 4);
  const ScalarFunction step{{{0.0, 0.0}, {100.0, 0.2}, {100.0, 0.9}, {400.0, 1.0}}};
  EXPECT_TRUE(lao::vtk::fromVTK(filled.GetPointer()) == step);
}

TEST(TransferFunctions, EmptyAndSinglePointColorFunctions) {
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 1, 1, 1); // toVTK must clear it
  lao::vtk::toVTK(ColorFunction{}, ctf);
  EXPECT_EQ(ctf->GetSize(), 0);
  EXPECT_TRUE(lao::vtk::fromVTK(ctf.GetPointer()).points.empty());

  const ColorFunction one{{{50.0, {0.2, 0.4, 0.6}}}};
  lao::vtk::toVTK(one, ctf);
  ASSERT_EQ(ctf->GetSize(), 1);
  EXPECT_TRUE(lao::vtk::fromVTK(ctf.GetPointer()) == one);
  EXPECT_LE(maxColorError(one, ctf, {-1000.0, 50.0, 1000.0}), 1e-15);
}

TEST(TransferFunctions, ClampingOffAndRangeColorsBecomeEndPoints) {
  vtkNew<vtkPiecewiseFunction> pwf;
  pwf->ClampingOff();
  pwf->AddPoint(0.0, 0.5);
  pwf->AddPoint(100.0, 1.0);
  const ScalarFunction s = lao::vtk::fromVTK(pwf.GetPointer());
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(pwf->GetValue(-1.0), 0.0);
  // Not x = 0 itself: unclamped vtkPiecewiseFunction (9.1) gives 0 at its first node too.
  EXPECT_LE(maxScalarError(s, pwf, {-1.0, std::nextafter(0.0, kInf), 50.0, 100.0, 101.0}), 1e-15);

  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0.1, 0.2, 0.3);
  ctf->AddRGBPoint(100.0, 0.4, 0.5, 0.6);
  ctf->UseAboveRangeColorOn();
  ctf->SetAboveRangeColor(1.0, 0.0, 1.0);
  const ColorFunction c = lao::vtk::fromVTK(ctf.GetPointer());
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_LE(maxColorError(c, ctf, {-50.0, 0.0, 50.0, 100.0, 150.0}), 1e-15);
  EXPECT_EQ(c.evaluate(150.0), glm::dvec3(1.0, 0.0, 1.0));

  lao::vtk::toVTK(s, pwf); // toVTK restores lao's reading: clamped, no range colours
  lao::vtk::toVTK(c, ctf);
  EXPECT_TRUE(pwf->GetClamping());
  EXPECT_FALSE(ctf->GetUseAboveRangeColor());
}
