// LAO drawn by 3D Slicer's own volume rendering: the Volume Rendering displayable manager, created by
// vtkMRMLThreeDViewDisplayableManagerFactory as Slicer's 3D view does, draws the logic's render volume with
// the LAO shading. The image is compared with the project's own renderer for the same camera, and a cavity
// is darker with LAO than without.
#include "SlicerTest.h"
#include "vtkMRMLLAOParametersNode.h"
#include "vtkSlicerLAOLogic.h"

#include "Error.h"
#include "ImageMetrics.h"
#include "LAOVolumeRendering.h"
#include "Pipeline.h"
#include "Presets.h"
#include "VTKAdapters.h"
#include "VolumeIO.h"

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

  SlicerView(const lao::Volume& ct, const lao::VolumeProperty& tf, const lao::LAOParameters& lao, int size)
      : view(size, size, {0, 0, 0}), size(size) {
    app->SetMRMLScene(scene);
    volumeRendering->SetMRMLScene(scene);
    logic->SetMRMLScene(scene);
    auto* volume = lao::test::addVolumeNode(scene, ct, "CT");
    auto* property = lao::test::addVolumePropertyNode(scene, tf, 1.0); // one voxel: Slicer's default
    vtkMRMLLAOParametersNode* node = logic->CreateParametersNode(volume);
    node->SetParameters(lao);
    node->SetAndObserveVolumePropertyNodeID(property->GetID());
    node->SetEngine("cpu");
    logic->SetActiveParametersNode(node);
    logic->SetShowInThreeDViews(true);

    viewNode = vtkMRMLViewNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLViewNode"));
    // Slicer's "Maximum" quality samples every tenth of the smallest spacing; the own renderer is set to the
    // same (render()). Its default, "Normal", locks the distance to the input spacing: about one sample a
    // voxel, which puts the first sample of a surface on its first opaque voxel and shows that voxel's light.
    viewNode->SetVolumeRenderingQuality(vtkMRMLViewNode::Maximum);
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
    auto* shader = logic->GetRenderDisplayNode()->GetShaderPropertyNode();
    lao::vtk::setLAOUniforms(
        shader->GetShaderProperty(), rs,
        lao::vtk::packGreyLight(*logic->GetPipeline().volume(), *logic->GetPipeline().light().light), false);
    shader->Modified();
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
  ASSERT_EQ(v.logic->GetRenderVolumeNode()->GetImageData()->GetNumberOfScalarComponents(), 2);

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
