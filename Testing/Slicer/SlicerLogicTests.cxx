// vtkSlicerLAOLogic on a real MRML scene: the light volume node equals lao::Pipeline's result voxel for
// voxel on an oblique, anisotropic volume and keeps the input's geometry; a moved clip plane restarts LAO
// once; errors are one line; closing the scene leaves no observers behind.
#include "SlicerTest.h"
#include "vtkMRMLLAOParametersNode.h"
#include "vtkSlicerLAOLogic.h"

#include "LAOCore/Phantom.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkMRMLGPURayCastVolumeRenderingDisplayNode.h>
#include <vtkMRMLMarkupsPlaneNode.h>
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLShaderPropertyNode.h>
#include <vtkMRMLVectorVolumeNode.h>
#include <vtkMRMLVolumePropertyNode.h>

#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <regex>

using lao::test::SlicerTest;

namespace {
// The logic's worker adds directions in steps of about 0.25 s, the reference all at once after the first:
// the light's float sums are grouped differently (Eq. 9 per step), so the last bits may differ (measured:
// 1 ulp). A wrong input differs by far more.
bool sameLight(float a, float b) {
  return std::abs(a - b) <= 4e-7f * std::max(1.0f, std::abs(b));
}

// An oblique (rotated about two axes), anisotropic CT: a bone shell with a cavity, in air.
lao::Volume obliqueCT() {
  lao::Geometry g;
  g.dims = {22, 20, 12};
  g.spacing = {0.8, 0.9, 2.0};
  g.origin = {-30.0, 12.5, 40.0};
  const glm::dmat4 r =
      glm::rotate(glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0, 0, 1)), 0.25, glm::dvec3(1, 0, 0));
  g.direction = glm::dmat3(r);
  lao::Volume v(g);
  const glm::dvec3 centre = g.indexToPhysical(glm::dvec3(g.dims - 1) * 0.5);
  for (int k = 0; k < g.dims.z; ++k)
    for (int j = 0; j < g.dims.y; ++j)
      for (int i = 0; i < g.dims.x; ++i) {
        const double d = glm::length(g.indexToPhysical(glm::dvec3(i, j, k)) - centre);
        v.at(i, j, k) = static_cast<std::int16_t>(d < 4 ? 0 : d < 8 ? 1200 : -1000);
      }
  return v;
}

lao::VolumeProperty boneTF() {
  lao::VolumeProperty vp;
  vp.color.points = {{-1000, {0.8, 0.6, 0.5}}, {1500, {1, 1, 0.9}}};
  vp.scalarOpacity.points = {{-1000, 0.0}, {100, 0.0}, {300, 0.6}, {1500, 0.9}};
  return vp;
}

// A scene as 3D Slicer holds it: the CT as a scalar volume node (geometry in IJKToRAS, image at origin 0
// and spacing 1), a volume property node with the main TF, and an LAO parameters node referencing both.
struct SlicerScene {
  vtkNew<vtkMRMLScene> scene;
  vtkNew<vtkSlicerLAOLogic> logic;
  vtkMRMLScalarVolumeNode* volume = nullptr;
  vtkMRMLVolumePropertyNode* property = nullptr;
  vtkMRMLLAOParametersNode* node = nullptr;
  lao::Volume ct = obliqueCT();

  SlicerScene() {
    scene->RegisterNodeClass(vtkNew<vtkMRMLVolumePropertyNode>().GetPointer());
    scene->RegisterNodeClass(vtkNew<vtkMRMLMarkupsPlaneNode>().GetPointer());
    scene->RegisterNodeClass(vtkNew<vtkMRMLGPURayCastVolumeRenderingDisplayNode>().GetPointer());
    scene->RegisterNodeClass(vtkNew<vtkMRMLShaderPropertyNode>().GetPointer());
    logic->SetMRMLScene(scene); // registers the parameters node class
    volume = lao::test::addVolumeNode(scene, ct, "CT");
    property = lao::test::addVolumePropertyNode(scene, boneTF(), 0.8);
    node = logic->CreateParametersNode(volume);
    node->SetAndObserveVolumePropertyNodeID(property->GetID());
    node->SetParameter("radius", 6.0);
    node->SetParameter("engine", "cpu");
    node->SetParameter("sliceSubdivision", "1"); // the input's own grid: the tests compare voxel for voxel
    logic->SetActiveParametersNode(node);
  }
  // What lao::Pipeline computes for the same CT, TF and parameters, without Slicer.
  std::shared_ptr<const lao::LightVolume> reference(int slices = 1) {
    lao::Pipeline p;
    p.setEngine(lao::Engine::CPU);
    p.setVolume(std::make_shared<lao::Volume>(lao::subdivideSlices(ct, slices)));
    p.setVolumeProperty(boneTF());
    lao::LAOParameters lp = node->GetParameters();
    // The volume property's unit distance is in voxels (as Slicer's volume rendering draws it): times the
    // mean spacing in mm.
    lp.opacityUnitDistance = 0.8 * std::cbrt(0.8 * 0.9 * 2.0);
    p.setParameters(lp);
    p.computeAll();
    return p.light().light;
  }
};
} // namespace

TEST_F(SlicerTest, LightVolumeNodeEqualsThePipelineOnTheInputGrid) {
  SlicerScene s;
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  EXPECT_EQ(s.logic->GetNumberOfDirectionsDone(), 20);
  EXPECT_EQ(s.logic->GetNumberOfDirections(), 20);
  vtkMRMLVectorVolumeNode* out = s.logic->GetLightVolumeNode();
  ASSERT_NE(out, nullptr);
  EXPECT_STREQ(out->GetName(), "CT LAO light");
  // Same geometry as the input, as Slicer stores it.
  vtkNew<vtkMatrix4x4> in, got;
  s.volume->GetIJKToRASMatrix(in);
  out->GetIJKToRASMatrix(got);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(got->GetElement(r, c), in->GetElement(r, c)) << r << "," << c;
  vtkImageData* image = out->GetImageData();
  ASSERT_NE(image, nullptr);
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(glm::ivec3(dims[0], dims[1], dims[2]), s.ct.geometry.dims);
  ASSERT_EQ(image->GetNumberOfScalarComponents(), 3);

  const auto ref = s.reference();
  ASSERT_TRUE(ref);
  std::size_t differ = 0, lit = 0;
  const float* v = static_cast<const float*>(image->GetScalarPointer());
  for (std::size_t i = 0; i < ref->voxels.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      differ += !sameLight(v[3 * i + c], ref->voxels[i][c]);
      lit += ref->voxels[i][c] < 0.99f;
    }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(lit, 100u) << "the shell occludes: the test would not see a wrong TF otherwise";
}

// 2 mm slices under 0.8-0.9 mm pixels: auto subdivides each gap (lao::sliceSubdivision of the geometry the
// node holds: 2 or 3, 2.0 / 0.8 rounds at its edge). The light node has n (slices - 1) + 1 slices over the
// input's physical extent and equals the pipeline on the subdivided CT.
TEST_F(SlicerTest, ThickSlicesAreSubdividedWithinTheInputsExtent) {
  SlicerScene s;
  const long restarts = s.logic->GetNumberOfLAORestarts();
  s.node->SetParameter("sliceSubdivision", "7");
  expectVTKMessages(1); // 7: refused, one error
  EXPECT_EQ(s.node->GetParameter("sliceSubdivision"), "1");
  s.node->SetParameter("sliceSubdivision", "auto");
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  EXPECT_GT(s.logic->GetNumberOfLAORestarts(), restarts);
  vtkMRMLVectorVolumeNode* out = s.logic->GetLightVolumeNode();
  ASSERT_NE(out, nullptr);
  int dims[3];
  out->GetImageData()->GetDimensions(dims);
  const glm::ivec3 d = s.ct.geometry.dims;
  vtkNew<vtkMatrix4x4> in, got;
  s.volume->GetIJKToRASMatrix(in);
  const int n = lao::sliceSubdivision(lao::vtk::fromImageData(s.volume->GetImageData(), in).geometry, 0);
  ASSERT_GE(n, 2);
  EXPECT_EQ(glm::ivec3(dims[0], dims[1], dims[2]), glm::ivec3(d.x, d.y, (d.z - 1) * n + 1));
  out->GetIJKToRASMatrix(got);
  for (int k = 0; k < d.z; ++k) { // light slice n k lies on input slice k
    const double a[4] = {1, 2, double(k), 1}, b[4] = {1, 2, double(n * k), 1};
    double pa[4], pb[4];
    in->MultiplyPoint(a, pa);
    got->MultiplyPoint(b, pb);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(pa[c], pb[c], 1e-9) << k;
  }
  const auto ref = s.reference(n);
  ASSERT_TRUE(ref);
  ASSERT_EQ(ref->voxels.size(), static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  const float* v = static_cast<const float*>(out->GetImageData()->GetScalarPointer());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < ref->voxels.size(); ++i) differ += !sameLight(v[3 * i], ref->voxels[i].x);
  EXPECT_EQ(differ, 0u);
  ASSERT_TRUE(s.logic->SetShowInThreeDViews(true)) << s.logic->GetLastError();
  s.logic->GetRenderVolumeNode()->GetImageData()->GetDimensions(dims);
  EXPECT_EQ(dims[2], (d.z - 1) * n + 1);
}

TEST_F(SlicerTest, MovingAClipPlaneReLightsItsRegionOnce) {
  SlicerScene s;
  auto* plane = vtkMRMLMarkupsPlaneNode::SafeDownCast(s.scene->AddNewNodeByClass("vtkMRMLMarkupsPlaneNode"));
  const glm::dvec3 c = s.ct.geometry.indexToPhysical(glm::dvec3(s.ct.geometry.dims - 1) * 0.5);
  plane->SetOriginWorld(-c.x, -c.y, c.z); // RAS
  plane->SetNormalWorld(0, 0, 1);
  s.node->AddAndObserveClipPlaneNodeID(plane->GetID());
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  const auto cut = s.logic->GetPipeline().light().light;
  const long restarts = s.logic->GetNumberOfLAORestarts(), regions = s.logic->GetNumberOfRegionUpdates();

  // A drag: several positions before the next Step(); then one region update (no restart).
  for (double dz : {0.5, 1.0, 1.5}) plane->SetOriginWorld(-c.x, -c.y, c.z + dz);
  EXPECT_EQ(s.logic->GetNumberOfRegionUpdates(), regions) << "events only record the change";
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  EXPECT_EQ(s.logic->GetNumberOfLAORestarts(), restarts);
  EXPECT_EQ(s.logic->GetNumberOfRegionUpdates(), regions + 1);
  EXPECT_NEAR(s.logic->GetPipeline().parameters().clipPlanes.at(0).origin.z, c.z + 1.5, 1e-9);
  EXPECT_NE(s.logic->GetPipeline().light().light->voxels, cut->voxels) << "the cut moved, the light changed";
  // Nothing changed: nothing redone.
  ASSERT_TRUE(s.logic->Compute());
  EXPECT_EQ(s.logic->GetNumberOfLAORestarts(), restarts);
  EXPECT_EQ(s.logic->GetNumberOfRegionUpdates(), regions + 1);

  // What Slicer's 3D view draws is cut too: below the plane (normal +S) the render volume holds air.
  ASSERT_TRUE(s.logic->SetShowInThreeDViews(true)) << s.logic->GetLastError();
  vtkImageData* drawn = s.logic->GetRenderVolumeNode()->GetImageData();
  const lao::Geometry& g = s.ct.geometry;
  int kept = 0, removed = 0;
  const int i = g.dims.x / 2, j = g.dims.y / 2;
  for (int k = 0; k < g.dims.z; ++k) {
    const double z = g.indexToPhysical(glm::dvec3(i, j, k)).z;
    const double hu = drawn->GetScalarComponentAsDouble(i, j, k, 0);
    if (z < c.z + 1.0) {
      ++removed;
      EXPECT_EQ(hu, -1000) << k;
      EXPECT_EQ(drawn->GetScalarComponentAsDouble(i, j, k, 1), 0) << k;
    } else if (z > c.z + 2.0) {
      ++kept;
      EXPECT_EQ(hu, s.ct.at(i, j, k)) << k;
    }
  }
  EXPECT_GT(removed, 2);
  EXPECT_GT(kept, 2);
}

TEST_F(SlicerTest, AMissingInputIsOneErrorLine) {
  SlicerScene s;
  s.node->SetAndObserveVolumeNodeID(nullptr);
  EXPECT_EQ(s.logic->Step(1.0), -1);
  expectVTKMessages(1);
  EXPECT_STREQ(s.logic->GetLastError(), "the LAO parameters node references no scalar volume");
  EXPECT_EQ(s.logic->GetLightVolumeNode(), nullptr);
}

// A volume whose LAO would need more than the node's memory limit is refused in one line before anything is
// converted or allocated; the light of the previous volume stays.
TEST_F(SlicerTest, AVolumeOverTheMemoryLimitIsRefusedAndTheLightStays) {
  SlicerScene s;
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  vtkMRMLVectorVolumeNode* lightNode = s.logic->GetLightVolumeNode();
  ASSERT_NE(lightNode, nullptr);
  vtkImageData* shownImage = lightNode->GetImageData();
  const auto light = s.logic->GetPipeline().light().light;
  const long restarts = s.logic->GetNumberOfLAORestarts();
  s.node->SetParameter("maxMemoryMB", "2");
  vtkMRMLScalarVolumeNode* large = lao::test::addVolumeNode(s.scene, lao::makeHeadPhantom(64), "Large");
  s.node->SetAndObserveVolumeNodeID(large->GetID());
  EXPECT_EQ(s.logic->Step(1.0), -1);
  expectVTKMessages(1);
  const std::string line = s.logic->GetLastError();
  std::smatch m;
  ASSERT_TRUE(std::regex_match(
      line, m,
      std::regex(lao::cat("volume node ", large->GetID(),
                          " \\(Large\\): 64 x 64 x 64 voxels need about ([0-9.]+) MiB for LAO with full LOD "
                          "and its view on every 4th voxel \\(about ([0-9.]+) bytes a voxel\\), over the "
                          "limit of 2 MiB \\(the LAO parameters node's maxMemoryMB\\)"))))
      << line;
  EXPECT_NEAR(std::stod(m[1]), 64.0 * 64 * 64 * std::stod(m[2]) / 1048576.0, 0.01) << line; // 3 digits
  EXPECT_EQ(s.logic->GetLightVolumeNode(), lightNode);
  EXPECT_EQ(lightNode->GetImageData(), shownImage) << "the shown light stays";
  EXPECT_EQ(s.logic->GetPipeline().light().light, light) << "the pipeline keeps the previous volume";
  EXPECT_EQ(s.logic->GetPipeline().volume()->dims(), s.ct.dims());
  // Back to the first volume (a node switch converts the volume again, as any other switch): its light.
  s.node->SetAndObserveVolumeNodeID(s.volume->GetID());
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  EXPECT_EQ(s.logic->GetNumberOfLAORestarts(), restarts + 1);
  const auto again = s.logic->GetPipeline().light().light;
  ASSERT_EQ(again->voxels.size(), light->voxels.size());
  int differ = 0;
  for (std::size_t i = 0; i < light->voxels.size(); ++i)
    for (int c = 0; c < 3; ++c) differ += !sameLight(again->voxels[i][c], light->voxels[i][c]);
  EXPECT_EQ(differ, 0);
}

// A volume whose 3D views over the whole grid would be over the node's memory limit, but not over every
// 2nd voxel: the light volume node and the render volume hold every 2nd voxel, the light equal to
// lao::Pipeline's at those voxels, and the light node's IJKToRAS spans the same extent.
TEST_F(SlicerTest, AViewOverTheMemoryLimitHoldsEverySecondVoxel) {
  SlicerScene s;
  const lao::Volume head = lao::makeHeadPhantom(64);
  vtkMRMLScalarVolumeNode* input = lao::test::addVolumeNode(s.scene, head, "Head");
  s.node->SetAndObserveVolumeNodeID(input->GetID());
  const lao::Settings st = s.node->GetSettings();
  s.node->SetParameter("maxMemoryMB",
                       (lao::viewBytes(head.geometry, st, 1) + lao::viewBytes(head.geometry, st, 2)) / 2 /
                           1048576.0);
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  EXPECT_EQ(s.logic->GetViewStep(), 2);
  vtkMRMLVectorVolumeNode* lightNode = s.logic->GetLightVolumeNode();
  vtkImageData* image = lightNode->GetImageData();
  int d[3];
  image->GetDimensions(d);
  EXPECT_EQ(d[0], 32); // 64 voxels: 0, 2, ..., 62
  EXPECT_EQ(d[1], 32);
  EXPECT_EQ(d[2], 32);
  vtkNew<vtkMatrix4x4> a, b;
  input->GetIJKToRASMatrix(a);
  lightNode->GetIJKToRASMatrix(b);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b->GetElement(r, c), 2.0 * a->GetElement(r, c), 1e-12);
    EXPECT_NEAR(b->GetElement(r, 3), a->GetElement(r, 3), 1e-12);
  }
  lao::Pipeline p; // the whole grid's light, without Slicer
  p.setEngine(lao::Engine::CPU);
  p.setVolume(std::make_shared<lao::Volume>(head));
  p.setVolumeProperty(boneTF());
  lao::LAOParameters lp = s.node->GetParameters();
  const glm::dvec3 sp = head.geometry.spacing;
  lp.opacityUnitDistance = 0.8 * std::cbrt(sp.x * sp.y * sp.z);
  p.setParameters(lp);
  p.computeAll();
  const auto whole = p.light().light;
  int differ = 0;
  for (int k = 0; k < 32; ++k)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i)
        for (int c = 0; c < 3; ++c)
          differ += !sameLight(static_cast<float>(image->GetScalarComponentAsDouble(i, j, k, c)),
                               whole->at(2 * i, 2 * j, 2 * k)[c]);
  EXPECT_EQ(differ, 0);
  ASSERT_TRUE(s.logic->SetShowInThreeDViews(true)) << s.logic->GetLastError();
  s.logic->GetRenderVolumeNode()->GetImageData()->GetDimensions(d);
  EXPECT_EQ(d[0] * d[1] * d[2], 32 * 32 * 32);
}

TEST_F(SlicerTest, SceneCloseLeavesNoObservers) {
  SlicerScene s;
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  vtkSmartPointer<vtkMRMLScalarVolumeNode> volume = s.volume;
  vtkSmartPointer<vtkMRMLLAOParametersNode> node = s.node;
  vtkSmartPointer<vtkMRMLVolumePropertyNode> property = s.property;
  ASSERT_TRUE(volume->HasObserver(vtkMRMLVolumeNode::ImageDataModifiedEvent));
  ASSERT_TRUE(node->HasObserver(vtkMRMLNode::ReferenceAddedEvent));
  s.scene->Clear(0);
  EXPECT_EQ(s.logic->GetActiveParametersNode(), nullptr);
  EXPECT_FALSE(volume->HasObserver(vtkMRMLVolumeNode::ImageDataModifiedEvent));
  EXPECT_FALSE(volume->HasObserver(vtkCommand::ModifiedEvent));
  EXPECT_FALSE(node->HasObserver(vtkMRMLNode::ReferenceAddedEvent));
  EXPECT_FALSE(node->HasObserver(vtkCommand::ModifiedEvent));
  EXPECT_FALSE(property->HasObserver(vtkCommand::ModifiedEvent));
  EXPECT_EQ(volume->GetReferenceCount(), 1) << "nothing but this test holds the volume";
}

// Each node change costs what its invalidation level says (docs/ARCHITECTURE.md), counted by the pipeline.
TEST_F(SlicerTest, NodeChangesRestartOnlyWhatTheyInvalidate) {
  SlicerScene s;
  s.node->SetParameter("multiresolution", "auto");
  ASSERT_TRUE(s.logic->Compute()) << s.logic->GetLastError();
  auto counters = [&] { return s.logic->GetPipeline().counters(); };
  const lao::PipelineCounters c0 = counters();

  s.volume->SetName("renamed"); // a node change that touches no input of LAO
  ASSERT_TRUE(s.logic->Compute());
  EXPECT_EQ(counters().volumes, c0.volumes);
  EXPECT_EQ(counters().laoRestarts, c0.laoRestarts);

  s.node->SetParameter("radius", 7.0); // LAO parameter: LAO restart only
  ASSERT_TRUE(s.logic->Compute());
  EXPECT_EQ(counters().laoRestarts, c0.laoRestarts + 1);
  EXPECT_EQ(counters().lodSelections, c0.lodSelections);
  EXPECT_EQ(counters().volumes, c0.volumes);

  s.property->GetVolumeProperty()->GetScalarOpacity()->AddPoint(600, 0.8); // main TF: LOD + LAO
  ASSERT_TRUE(s.logic->Compute());
  EXPECT_EQ(counters().lodSelections, c0.lodSelections + 1);
  EXPECT_EQ(counters().laoRestarts, c0.laoRestarts + 2);
  EXPECT_EQ(counters().volumes, c0.volumes);

  s.volume->GetImageData()->Modified(); // data: everything
  ASSERT_TRUE(s.logic->Compute());
  EXPECT_EQ(counters().volumes, c0.volumes + 1);
  EXPECT_EQ(counters().laoRestarts, c0.laoRestarts + 3);
}
