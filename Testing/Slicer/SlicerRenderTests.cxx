// LAO drawn by 3D Slicer's own volume rendering: the Volume Rendering displayable manager, created by
// vtkMRMLThreeDViewDisplayableManagerFactory as Slicer's 3D view does, draws the logic's render volume with
// the LAO shading. The image is compared with the project's own renderer for the same camera, and a cavity
// is darker with LAO than without.
#include "SlicerTest.h"
#include "vtkMRMLLAOParametersNode.h"
#include "vtkSlicerLAOLogic.h"

#include "LAOCore/Error.h"
#include "LAOCore/ImageMetrics.h"
#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkMRMLApplicationLogic.h>
#include <vtkMRMLDisplayableManagerGroup.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLShaderPropertyNode.h>
#include <vtkMRMLThreeDViewDisplayableManagerFactory.h>
#include <vtkMRMLThreeDViewInteractorStyle.h>
#include <vtkMRMLVectorVolumeNode.h>
#include <vtkMRMLViewNode.h>
#include <vtkMRMLVolumePropertyNode.h>
#include <vtkMRMLVolumeRenderingDisplayNode.h>
#include <vtkSlicerVolumeRenderingLogic.h>

#include <vtkAutoInit.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

// As qSlicerVolumeRenderingModule does: registers the displayable manager's VTK object factory.
VTK_MODULE_INIT(vtkSlicerVolumeRenderingModuleMRMLDisplayableManager);

using lao::test::SlicerTest;

namespace {
// A tissue slab facing the anterior camera with a cylindrical pit drilled into it (as the VTK-view tests),
// anisotropic like CT (1 x 1 x 1.5 mm).
lao::Volume pit() {
  lao::Geometry g;
  g.dims = {48, 48, 32};
  g.spacing = {1.0, 1.0, 1.5};
  lao::Volume v(g);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.indexToPhysical(glm::dvec3(i, j, k));
        const bool slab =
            p.y >= 16.0 && p.y <= 44.0 && p.x >= 2.0 && p.x <= 45.0 && p.z >= 2.0 && p.z <= 44.0;
        const bool hole = std::hypot(p.x - 23.5, p.z - 23.25) < 5.0 && p.y < 32.0;
        v.at(i, j, k) = static_cast<std::int16_t>(slab && !hole ? 1000 : 0);
      }
  return v;
}

lao::VolumeProperty slabTF() {
  lao::VolumeProperty vp;
  vp.color.points = {{0, {0.9, 0.9, 0.9}}, {1000, {0.9, 0.9, 0.9}}};
  vp.scalarOpacity.points = {{0, 0.0}, {200, 0.0}, {800, 1.0}, {1000, 1.0}};
  return vp;
}

// A CT in a scene as 3D Slicer holds it, LAO computed by the logic and shown through Slicer's volume
// rendering, and one 3D view built as qMRMLThreeDView does (view node, interactor style, the displayable
// managers its factory makes for the renderer).
struct SlicerView {
  vtkNew<vtkMRMLScene> scene;
  vtkNew<vtkMRMLApplicationLogic> app;
  vtkNew<vtkSlicerVolumeRenderingLogic> volumeRendering; // registers the Volume Rendering nodes
  vtkNew<vtkSlicerLAOLogic> logic;
  lao::vtk::OffscreenView view;
  vtkNew<vtkRenderWindowInteractor> interactor; // not started: the displayable managers observe its style
  vtkNew<vtkMRMLThreeDViewInteractorStyle> style;
  vtkSmartPointer<vtkMRMLDisplayableManagerGroup> group;
  vtkMRMLViewNode* viewNode = nullptr;
  int size;

  SlicerView(const lao::Volume& ct, const lao::VolumeProperty& tf, const lao::LAOParameters& lao, int size,
             int quality = vtkMRMLViewNode::Maximum, const char* multiresolution = "full")
      : view(size, size, {0, 0, 0}), size(size) {
    app->SetMRMLScene(scene);
    volumeRendering->SetMRMLScene(scene);
    logic->SetMRMLScene(scene);
    auto* volume = lao::test::addVolumeNode(scene, ct, "CT");
    auto* property = lao::test::addVolumePropertyNode(scene, tf, 1.0); // one voxel: Slicer's default
    vtkMRMLLAOParametersNode* node = logic->CreateParametersNode(volume);
    node->SetParameters(lao);
    node->SetAndObserveVolumePropertyNodeID(property->GetID());
    node->SetParameter("engine", "cpu");
    node->SetParameter("multiresolution", multiresolution);
    logic->SetActiveParametersNode(node);
    logic->SetShowInThreeDViews(true);

    viewNode = vtkMRMLViewNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLViewNode"));
    // Slicer's "Maximum" quality samples every tenth of the smallest spacing; the own renderer is set to the
    // same (render()). Its default, "Normal", locks the distance to the input spacing: about one sample a
    // voxel, which puts the first sample of a surface on its first opaque voxel and shows that voxel's light.
    viewNode->SetVolumeRenderingQuality(quality);
    interactor->SetRenderWindow(view.window());
    style->SetInteractor(interactor);
    vtkMRMLThreeDViewDisplayableManagerFactory* factory =
        vtkMRMLThreeDViewDisplayableManagerFactory::GetInstance();
    factory->SetMRMLApplicationLogic(app);
    if (!factory->IsDisplayableManagerRegistered("vtkMRMLVolumeRenderingDisplayableManager"))
      factory->RegisterDisplayableManager("vtkMRMLVolumeRenderingDisplayableManager");
    group = vtkSmartPointer<vtkMRMLDisplayableManagerGroup>::Take(
        factory->InstantiateDisplayableManagers(view.renderer()));
    group->SetMRMLDisplayableNode(viewNode);
    style->SetDisplayableManagers(group);
  }
  bool compute() {
    if (!logic->Compute()) return false;
    view.window()->Render();
    viewNode->InvokeEvent(vtkMRMLViewNode::GraphicalResourcesCreatedEvent); // as qMRMLThreeDView does
    return view.renderer()->GetVolumes()->GetNumberOfItems() > 0;
  }
  lao::RenderSettings settings() const {
    lao::RenderSettings rs;
    rs.width = rs.height = size;
    rs.terminationOpacity = 1.0 - 1.0 / 255.0; // VTK's g_opacityThreshold
    rs.stepFactor = 0.1;                       // Slicer's Maximum quality
    return rs;
  }
  lao::RGBImage own(const lao::Camera& cam, lao::Shading shading = lao::Shading::LAO) {
    lao::RenderSettings rs = settings();
    rs.shading = shading;
    return logic->GetPipeline().render(cam, rs);
  }
  lao::RGBImage slicer(const lao::Camera& cam, lao::Shading shading = lao::Shading::LAO) {
    lao::RenderSettings rs = settings();
    rs.shading = shading;
    logic->SetRenderSettings(rs);
    return view.render(cam);
  }
};

#define REQUIRE_DISPLAY()                                                                                    \
  try {                                                                                                      \
    lao::vtk::requireDisplay();                                                                              \
  } catch (const lao::EnvironmentError& e) {                                                                 \
    GTEST_SKIP() << e.what();                                                                                \
  }
} // namespace

TEST_F(SlicerTest, VolumeRenderingDisplayableManagerDrawsLAO) {
  REQUIRE_DISPLAY();
  const lao::Volume ct = pit();
  lao::LAOParameters lao;
  SlicerView v(ct, slabTF(), lao, 192);
  ASSERT_TRUE(v.compute()) << v.logic->GetLastError() << " (or the displayable manager drew nothing)";
  ASSERT_EQ(v.logic->GetRenderVolumeNode()->GetImageData()->GetNumberOfScalarComponents(), 4); // HU, RGB

  const lao::Camera cam =
      lao::Camera::fromView(lao::ViewPreset::Anterior, ct.geometry, lao::Projection::Orthographic);
  const lao::RGBImage slicer = v.slicer(cam), own = v.own(cam);
  const double db = lao::psnr(own, slicer);
  std::printf("pit phantom: Slicer's volume rendering vs own renderer: PSNR %.2f dB\n", db);
  EXPECT_GE(db, 30.0); // the VTK-view bound (VTKRender tests): ray start, TF tables, 8-bit compositing
  lao::writePng(slicer, "slicer-dm-pit.png");

  // The cavity floor, lit by LAO, is darker than the open slab face; without LAO both show the TF colour.
  const double ppm = v.size / (2.0 * cam.parallelScale); // pixels per mm
  auto cavityRatio = [&](const lao::RGBImage& img) {
    const int c = v.size / 2, r = static_cast<int>(2.0 * ppm), open = c - static_cast<int>(14.0 * ppm);
    return lao::meanLuminance(img, c - r, c - r, c + r, c + r) /
           std::max(1.0, lao::meanLuminance(img, open - r, c - r, open + r, c + r));
  };
  const double withLAO = cavityRatio(slicer), without = cavityRatio(v.slicer(cam, lao::Shading::None));
  std::printf("cavity / open face luminance: %.2f with LAO, %.2f without (own renderer: %.2f)\n", withLAO,
              without, cavityRatio(own));
  EXPECT_LT(withLAO, 0.8 * without);
  EXPECT_GT(without, 0.9);
  EXPECT_NEAR(withLAO, cavityRatio(own), 0.05);
}

TEST_F(SlicerTest, VolumeRenderingDisplayableManagerDrawsTheHeadCTWithLAO) {
  REQUIRE_DISPLAY();
  const std::string folder = std::string(LAO_SHARED_DATA) + "/ct/slicer_ctheadaxial_64";
  if (!std::filesystem::exists(folder)) GTEST_SKIP() << folder << " is absent (the shared CT data)";
  const lao::Volume ct = lao::readVolume(folder).volume;
  const lao::Preset bone = lao::findPreset("ct-bone");
  SlicerView v(ct, bone.volumeProperty, bone.lao, 256);
  ASSERT_TRUE(v.compute()) << v.logic->GetLastError() << " (or the displayable manager drew nothing)";
  for (lao::ViewPreset view : {lao::ViewPreset::Anterior, lao::ViewPreset::Left}) {
    const lao::Camera cam = lao::Camera::fromView(view, ct.geometry, lao::Projection::Orthographic);
    const lao::RGBImage slicer = v.slicer(cam);
    const double db = lao::psnr(v.own(cam), slicer);
    std::printf("head CT, %s: Slicer's volume rendering vs own renderer: PSNR %.2f dB\n", lao::toString(view),
                db);
    EXPECT_GE(db, 30.0) << lao::toString(view);
    EXPECT_GT(lao::meanLuminance(slicer, 96, 96, 160, 160), 30.0); // the head is there, lit
    lao::writePng(slicer, std::string("slicer-dm-head-") + lao::toString(view) + ".png");
    lao::writePng(v.own(cam), std::string("own-head-") + lao::toString(view) + ".png");
  }
}

namespace {
// A slab face-on to the anterior camera with an emitting rod lying on its face, along S: the face beside
// the rod sees it through the air and is lit green by it (Eq. 8); the glow itself shows where the rod is.
lao::Volume glowSlab() {
  lao::Geometry g;
  g.dims = {48, 48, 32};
  g.spacing = {1.0, 1.0, 1.5};
  lao::Volume v(g);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const glm::dvec3 p = g.indexToPhysical(glm::dvec3(i, j, k));
        const bool slab =
            p.y >= 16.0 && p.y <= 44.0 && p.x >= 2.0 && p.x <= 45.0 && p.z >= 2.0 && p.z <= 44.0;
        const bool rod = std::hypot(p.x - 23.5, p.y - 16.0) < 3.0 && p.z >= 2.0 && p.z <= 44.0;
        v.at(i, j, k) = static_cast<std::int16_t>(rod ? 2000 : slab ? 1000 : 0);
      }
  return v;
}

// Half-opaque tissue: rays enter the rod far enough to meet its emitting core (an opacity of 1 would stop
// them at its first voxel, whose trilinear HU is below the emission's).
lao::VolumeProperty glowTF() {
  lao::VolumeProperty vp;
  vp.color.points = {{0, {0.9, 0.9, 0.9}}, {2000, {0.9, 0.9, 0.9}}};
  vp.scalarOpacity.points = {{0, 0.0}, {200, 0.0}, {800, 0.5}, {2000, 0.5}};
  return vp;
}

lao::LAOParameters glowLAO() {
  lao::LAOParameters p;
  p.emission.enabled = true;
  // Green: grey tissue under grey light has no hue, so the hue beside the rod is the light's own tint.
  p.emission.color.points = {{1400, {0.15, 1.0, 0.2}}, {2000, {0.15, 1.0, 0.2}}};
  p.emission.strength.points = {{1400, 0.0}, {1600, 2.0}, {2000, 2.0}};
  p.emission.gain = 5.0; // a strong glow: its light is what the test looks at
  return p;
}
} // namespace

// Coloured light in Slicer's 3D view: the render volume carries the light's RGB (four int16 components,
// drawn dependent as Slicer's displayable manager does, LAOPresentation.h), so the tissue beside an emitter
// is tinted as in the own renderer.
TEST_F(SlicerTest, EmissionTintsTheNeighbourhoodAsInTheOwnRenderer) {
  REQUIRE_DISPLAY();
  const lao::Volume ct = glowSlab();
  SlicerView v(ct, glowTF(), glowLAO(), 192);
  ASSERT_TRUE(v.compute()) << v.logic->GetLastError();
  const lao::Camera cam =
      lao::Camera::fromView(lao::ViewPreset::Anterior, ct.geometry, lao::Projection::Orthographic);
  const lao::RGBImage slicer = v.slicer(cam), own = v.own(cam);
  lao::writePng(slicer, "slicer-dm-glow.png");
  lao::writePng(own, "own-glow.png");
  const double db = lao::psnr(own, slicer);
  // A patch of plain tissue 4-6 mm beside the rod's axis (radius 3 mm): lit by it, not emitting.
  const double ppm = v.size / (2.0 * cam.parallelScale);
  const int c = v.size / 2, x0 = c + static_cast<int>(4.0 * ppm), x1 = c + static_cast<int>(6.0 * ppm);
  const int y0 = c - static_cast<int>(6.0 * ppm), y1 = c + static_cast<int>(6.0 * ppm);
  const double hueSlicer = lao::meanHue(slicer, x0, y0, x1, y1), hueOwn = lao::meanHue(own, x0, y0, x1, y1);
  std::printf("glow slab: Slicer vs own PSNR %.2f dB; hue beside the rod: Slicer %.1f, own %.1f degrees\n",
              db, hueSlicer, hueOwn);
  EXPECT_GE(db, 30.0);
  const double hueDifference = std::abs(std::remainder(hueSlicer - hueOwn, 360.0));
  EXPECT_LE(hueDifference, 10.0);
  EXPECT_NEAR(hueOwn, 120.0, 30.0) << "the own renderer's neighbour is green-lit";
  // The tint is as strong: the neighbour's green excess over the far side of the face, against the own's.
  const int far0 = c - static_cast<int>(18.0 * ppm), far1 = c - static_cast<int>(15.0 * ppm);
  auto greenness = [&](const lao::RGBImage& im, int a, int b) {
    double r = 0, g = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = a; x < b; ++x) r += im.pixel(x, y)[0], g += im.pixel(x, y)[1];
    return g / std::max(1.0, r);
  };
  const double tintSlicer = greenness(slicer, x0, x1) / greenness(slicer, far0, far1) - 1.0,
               tintOwn = greenness(own, x0, x1) / greenness(own, far0, far1) - 1.0;
  std::printf("green excess beside the rod: Slicer %.3f, own %.3f\n", tintSlicer, tintOwn);
  EXPECT_GT(tintOwn, 0.05);
  EXPECT_NEAR(tintSlicer, tintOwn, 0.3 * tintOwn);
}

// At Slicer's default quality ("Normal": about one sample a voxel) the image shows no slice-period or
// sample-plane stripes: the replacement jitters each pixel's samples and reads the light quadratically, as
// `lao render` does by default. The stripe measure (periodicComponent, rows and columns over the tissue)
// of Slicer's image stays within 2x of the own renderer's default image with the same camera.
namespace {
// Renders `folder` with ct-bone at Slicer's Normal quality and with `lao render`'s defaults from the front;
// returns false (skip) when the data is absent.
void expectCleanAtNormalQuality(const std::string& folder, const char* multiresolution, const char* name) {
  const lao::Volume ct = lao::readVolume(folder).volume;
  const lao::Preset bone = lao::findPreset("ct-bone");
  SlicerView v(ct, bone.volumeProperty, bone.lao, 256, vtkMRMLViewNode::Normal, multiresolution);
  ASSERT_TRUE(v.compute()) << v.logic->GetLastError();
  const lao::Camera cam =
      lao::Camera::fromView(lao::ViewPreset::Anterior, ct.geometry, lao::Projection::Orthographic);
  lao::RenderSettings rs; // `lao render`'s defaults: lao+phong, half-voxel steps, jitter, quadratic light
  rs.width = rs.height = v.size;
  rs.shading = lao::Shading::LAOPhong;
  const lao::RGBImage own = v.logic->GetPipeline().render(cam, rs);
  v.logic->SetRenderSettings(rs);
  const lao::RGBImage slicer = v.view.render(cam);
  lao::writePng(slicer, std::string("slicer-dm-") + name + "-anterior-normal.png");
  lao::writePng(own, std::string("own-") + name + "-anterior-default.png");
  const int a = v.size / 5, b = v.size - v.size / 5;
  const double sRows = lao::periodicComponent(slicer, a, a, b, b, false),
               sCols = lao::periodicComponent(slicer, a, a, b, b, true),
               oRows = lao::periodicComponent(own, a, a, b, b, false),
               oCols = lao::periodicComponent(own, a, a, b, b, true);
  std::printf(
      "%s at Normal quality: stripes rows %.4f columns %.4f (own renderer %.4f, %.4f); PSNR %.2f dB\n", name,
      sRows, sCols, oRows, oCols, lao::psnr(own, slicer));
  EXPECT_LE(sRows, 2.0 * oRows);
  EXPECT_LE(sCols, 2.0 * oCols);
  EXPECT_GT(lao::meanLuminance(slicer, a, a, b, b), 20.0); // the CT is there, lit
}
} // namespace

// At Slicer's default quality ("Normal": about one sample a voxel) the image shows no slice-period or
// sample-plane stripes: the replacement jitters each pixel's samples and reads the light quadratically, as
// `lao render` does by default. The stripe measure (periodicComponent, rows and columns over the middle of
// the view) of Slicer's image stays within 2x of the own renderer's default image with the same camera.
TEST_F(SlicerTest, NormalQualityImageIsAsCleanAsTheOwnRenderers) {
  REQUIRE_DISPLAY();
  const std::string folder = std::string(LAO_SHARED_DATA) + "/ct/slicer_ctheadaxial_64";
  if (!std::filesystem::exists(folder)) GTEST_SKIP() << folder << " is absent (the shared CT data)";
  expectCleanAtNormalQuality(folder, "full", "head");
}

// The same on the pancreas CT (3 mm slices, subdivided 3x by the logic), with auto LOD as the viewer uses.
TEST_F(SlicerTest, NormalQualityPancreasImageIsAsCleanAsTheOwnRenderers) {
  REQUIRE_DISPLAY();
  const std::string folder = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001";
  if (!std::filesystem::exists(folder)) GTEST_SKIP() << folder << " is absent (the shared CT data)";
  expectCleanAtNormalQuality(folder, "auto", "pancreas");
}
