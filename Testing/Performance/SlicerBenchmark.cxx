// 3D Slicer's main thread while LAO computes (issue benchmark, not a test; Slicer mode): the logic on a
// scene with a CT, stepped from a 50 ms tick as the module panel's timer does (vtkSlicerLAOLogic::Step(0):
// forward changes, swap in published light), and Slicer's 3D view (the volume rendering displayable
// manager) rendered after each new light. Reports the main thread's busy stretches — the longest and the
// 99th percentile, without the VTK frame, which is reported on its own — during a full pass after the CT is
// picked and during a 3 s TF drag (an opacity point moved every 50 ms). --main-thread runs the same pass
// the way the logic did before it had a worker: lao::Pipeline::step(0.1) on the main thread.
//   xvfb-run -a -s "-screen 0 1280x1024x24" build-slicer/Testing/Slicer/lao-bench-slicer [--input DIR]
//     [--preset NAME] [--lod auto|full] [--main-thread]
#include "SlicerTest.h"
#include "vtkMRMLLAOParametersNode.h"
#include "vtkSlicerLAOLogic.h"

#include "LAOIO/Presets.h"
#include "LAOIO/VolumeIO.h"
#include "LAOPipeline/Pipeline.h"
#include "LAOVTK/LAOVolumeRendering.h"

#include <vtkMRMLApplicationLogic.h>
#include <vtkMRMLDisplayableManagerGroup.h>
#include <vtkMRMLThreeDViewDisplayableManagerFactory.h>
#include <vtkMRMLThreeDViewInteractorStyle.h>
#include <vtkMRMLViewNode.h>
#include <vtkSlicerVolumeRenderingLogic.h>

#include <vtkAutoInit.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

VTK_MODULE_INIT(vtkSlicerVolumeRenderingModuleMRMLDisplayableManager);

namespace {
using Clock = std::chrono::steady_clock;
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
struct Stretches {
  std::vector<double> busy, frames;
  void print(const char* what, double seconds) {
    std::sort(busy.begin(), busy.end());
    std::sort(frames.begin(), frames.end());
    auto p99 = [](const std::vector<double>& v) { return v.empty() ? 0.0 : v[(v.size() - 1) * 99 / 100]; };
    std::printf(
        "%-34s %6.1f s: main thread busy max %7.1f ms, p99 %7.1f ms (%zu ticks); VTK frame max %6.1f ms,"
        " %zu frames\n",
        what, seconds, busy.empty() ? 0.0 : busy.back(), p99(busy), busy.size(),
        frames.empty() ? 0.0 : frames.back(), frames.size());
  }
};
// The logic's Step(0.1) before the worker: lao::Pipeline::step on this thread.
void mainThreadPass(const lao::Volume& ct, const lao::Preset& p, const std::string& lod) {
  lao::Pipeline pipeline;
  lao::LODOptions options;
  options.mode = lod == "auto" ? lao::LODMode::Auto : lao::LODMode::Full;
  pipeline.setEngine(lao::Engine::CPU);
  pipeline.setLOD(options);
  pipeline.setVolume(
      std::make_shared<lao::Volume>(lao::subdivideSlices(ct, lao::sliceSubdivision(ct.geometry, 0))));
  pipeline.setVolumeProperty(p.volumeProperty);
  pipeline.setParameters(p.lao);
  Stretches pass;
  const auto t0 = Clock::now();
  for (bool done = false; !done;) {
    const auto a = Clock::now();
    done = pipeline.step(0.1).complete();
    pass.busy.push_back(ms(a, Clock::now()));
  }
  pass.print("full pass after picking the CT", ms(t0, Clock::now()) / 1e3);
}

// Slicer's 3D view on an offscreen window: a view node, its interactor style and the displayable managers
// (the volume rendering one draws LAO).
struct ThreeDView {
  vtkNew<vtkRenderWindowInteractor> interactor;
  vtkNew<vtkMRMLThreeDViewInteractorStyle> style;
  vtkSmartPointer<vtkMRMLDisplayableManagerGroup> group;
  ThreeDView(vtkMRMLScene* scene, vtkMRMLApplicationLogic* app, lao::vtk::OffscreenView& view) {
    auto* viewNode = vtkMRMLViewNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLViewNode"));
    interactor->SetRenderWindow(view.window());
    style->SetInteractor(interactor);
    auto* factory = vtkMRMLThreeDViewDisplayableManagerFactory::GetInstance();
    factory->SetMRMLApplicationLogic(app);
    if (!factory->IsDisplayableManagerRegistered("vtkMRMLVolumeRenderingDisplayableManager"))
      factory->RegisterDisplayableManager("vtkMRMLVolumeRenderingDisplayableManager");
    group = vtkSmartPointer<vtkMRMLDisplayableManagerGroup>::Take(
        factory->InstantiateDisplayableManagers(view.renderer()));
    group->SetMRMLDisplayableNode(viewNode);
    style->SetDisplayableManagers(group);
  }
};

// The logic with its worker: a full pass after picking the CT, then a 3 s TF drag, one panel timer tick
// every 50 ms.
void logicPasses(const lao::Volume& ct, const lao::Preset& p, const std::string& lod) {
  vtkNew<vtkMRMLScene> scene;
  vtkNew<vtkMRMLApplicationLogic> app;
  vtkNew<vtkSlicerVolumeRenderingLogic> volumeRendering;
  vtkNew<vtkSlicerLAOLogic> logic;
  app->SetMRMLScene(scene);
  volumeRendering->SetMRMLScene(scene);
  logic->SetMRMLScene(scene);
  lao::vtk::OffscreenView view(512, 512, {0, 0, 0});
  ThreeDView threeD(scene, app, view);

  const auto tPick = Clock::now();
  auto* volume = lao::test::addVolumeNode(scene, ct, "CT");
  auto* property = lao::test::addVolumePropertyNode(scene, p.volumeProperty, 1.0);
  vtkMRMLLAOParametersNode* node = logic->CreateParametersNode(volume);
  node->SetParameters(p.lao);
  node->SetAndObserveVolumePropertyNodeID(property->GetID());
  node->SetParameter("engine", "cpu");
  node->SetParameter("multiresolution", lod);
  logic->SetActiveParametersNode(node);
  logic->SetShowInThreeDViews(true);
  const lao::Camera cam =
      lao::Camera::fromView(lao::ViewPreset::Anterior, ct.geometry, lao::Projection::Perspective);

  // One tick of the panel's timer; renders when new light was swapped in.
  int shown = -1;
  auto tick = [&](Stretches& s) {
    const auto a = Clock::now();
    const int r = logic->Step(0.0);
    s.busy.push_back(ms(a, Clock::now()));
    if (logic->GetNumberOfDirectionsDone() != shown) {
      shown = logic->GetNumberOfDirectionsDone();
      const auto f = Clock::now();
      lao::vtk::applyCamera(cam, view.renderer()->GetActiveCamera());
      view.window()->Render();
      s.frames.push_back(ms(f, Clock::now()));
    }
    std::this_thread::sleep_until(a + std::chrono::milliseconds(50));
    return r;
  };
  Stretches pass;
  while (tick(pass) == 0) {
  }
  pass.print("full pass after picking the CT", ms(tPick, Clock::now()) / 1e3);

  Stretches drag;
  vtkPiecewiseFunction* opacity = property->GetVolumeProperty()->GetScalarOpacity();
  const auto tDrag = Clock::now();
  for (int i = 0; ms(tDrag, Clock::now()) < 3000.0; ++i) { // an opacity point moved every tick
    double node4[4];
    opacity->GetNodeValue(1, node4);
    node4[0] += (i % 2 ? -2.0 : 2.0);
    opacity->SetNodeValue(1, node4);
    tick(drag);
  }
  while (tick(drag) == 0) {
  }
  drag.print("TF drag (3 s) and its light", ms(tDrag, Clock::now()) / 1e3);
}
} // namespace

int main(int argc, char** argv) {
  std::string input = std::string(LAO_SHARED_DATA) + "/ct/pancreas_ct_cb_001", preset = "ct-bone",
              lod = "auto";
  bool mainThread = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--main-thread") mainThread = true;
    if (i + 1 < argc && a == "--input")
      input = argv[++i];
    else if (i + 1 < argc && a == "--preset")
      preset = argv[++i];
    else if (i + 1 < argc && a == "--lod")
      lod = argv[++i];
  }
  try {
    lao::vtk::requireDisplay();
    const lao::Volume ct = lao::readVolume(input).volume;
    const lao::Preset p = lao::findPreset(preset);
    std::printf("input %s (%dx%dx%d), %s, LOD %s, CPU engine, %s\n", input.c_str(), ct.geometry.dims.x,
                ct.geometry.dims.y, ct.geometry.dims.z, preset.c_str(), lod.c_str(),
                mainThread ? "LAO on the main thread (before the worker)" : "LAO on the logic's worker");
    if (mainThread)
      mainThreadPass(ct, p, lod);
    else
      logicPasses(ct, p, lod);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lao-bench-slicer: %s\n", e.what());
    return 1;
  }
  return 0;
}
