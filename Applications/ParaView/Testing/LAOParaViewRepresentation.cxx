// The "LAO Volume" representation in ParaView's own render view (a builtin session's server manager, no
// Python): the head phantom through ParaView's NRRD reader and LAO Light, shown with Representation = "LAO
// Volume" and ct-bone as the view's colour map and opacity function. The light must darken the view into
// the skull: the same view with the representation's LAOLighting off (light 1) is brighter in the orbits
// than with LAO, by more than on the open forehead (as LAOParaViewComposite checks for LAOVolume itself).
//   xvfb-run LAOParaViewRepresentation PLUGIN PHANTOM.nrrd PREFIX
// Writes PREFIX.png (the default exposure), PREFIX-lit-dim.png and PREFIX-unlit-dim.png; exit 0 on PASS.
// With --server HOST:PORT the same runs as a client of a pvserver (on N ranks: each lights and draws its
// piece, IceT composites them, the client gets the image), as ParaView's GUI connected to a cluster.
#include "TestPhantom.h"

#include "LAOIO/Presets.h"

#include <vtkCamera.h>
#include <vtkCompositeRepresentation.h>
#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInitializationHelper.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkPVRenderView.h>
#include <vtkPVSession.h>
#include <vtkPointData.h>
#include <vtkProcessModule.h>
#include <vtkRenderer.h>
#include <vtkSMPVRepresentationProxy.h>
#include <vtkSMParaViewPipelineControllerWithRendering.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyManager.h>
#include <vtkSMRenderViewProxy.h>
#include <vtkSMSaveScreenshotProxy.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVector.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {
constexpr int kSize = 512;
constexpr int kPhantom = 96;
// As LAOParaViewComposite (LAOVolume drawn alone: x2.35 in the orbits, x1.92 on the forehead): light 1
// against LAO's light at a quarter of the default exposure (at 2 the unlit skull clips to white).
constexpr double kDimExposure = 0.5, kMinOrbitBrightening = 2.0, kMinCavityDarkening = 1.1;
int failures = 0;

void check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAIL", what.c_str());
  std::fflush(stdout);
  failures += !ok;
}

// Mean Rec. 709 luminance of the (2r+1)^2 pixels around (x, y) (bottom row 0, as VTK's images).
double luminance(vtkImageData* image, int x, int y, int r) {
  int dims[3];
  image->GetDimensions(dims);
  vtkDataArray* a = image->GetPointData()->GetScalars();
  double sum = 0.0;
  int n = 0;
  for (int j = std::max(0, y - r); j <= std::min(dims[1] - 1, y + r); ++j)
    for (int i = std::max(0, x - r); i <= std::min(dims[0] - 1, x + r); ++i, ++n) {
      const vtkIdType id = static_cast<vtkIdType>(j) * dims[0] + i;
      sum +=
          0.2126 * a->GetComponent(id, 0) + 0.7152 * a->GetComponent(id, 1) + 0.0722 * a->GetComponent(id, 2);
    }
  return n ? sum / n : 0.0;
}

// PSNR of two captures of the same size (RGB, 8 bits).
double psnr(vtkImageData* a, vtkImageData* b) {
  vtkDataArray* x = a->GetPointData()->GetScalars();
  vtkDataArray* y = b->GetPointData()->GetScalars();
  double sse = 0.0;
  for (vtkIdType i = 0; i < x->GetNumberOfTuples(); ++i)
    for (int c = 0; c < 3; ++c) sse += std::pow(x->GetComponent(i, c) - y->GetComponent(i, c), 2.0);
  const double mse = sse / (3.0 * static_cast<double>(x->GetNumberOfTuples()));
  return mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 99.0;
}

// The share of pixels brighter than the black background.
double coverage(vtkImageData* image) {
  int dims[3];
  image->GetDimensions(dims);
  int lit = 0;
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) lit += luminance(image, x, y, 0) > 8.0;
  return static_cast<double>(lit) / (static_cast<double>(dims[0]) * dims[1]);
}

void writePNG(vtkImageData* image, const std::string& path) {
  vtkNew<vtkPNGWriter> w;
  w->SetInputData(image);
  w->SetFileName(path.c_str());
  w->Write();
}

// ct-bone's main TF as the representation's colour map and opacity function (RGBPoints, Points), kept as
// given (no automatic rescale to the data range, interpolated in RGB), and its shading coefficients as the
// representation's (ParaView's defaults are ambient 0, diffuse 1, specular 0: the LAO light scales k_a).
void setMainTF(vtkSMProxy* rep) {
  const lao::VolumeProperty vp = lao::findPreset("ct-bone").volumeProperty;
  vtkSMProxy* lut = vtkSMPropertyHelper(rep, "LookupTable").GetAsProxy();
  vtkSMProxy* pwf = vtkSMPropertyHelper(rep, "ScalarOpacityFunction").GetAsProxy();
  std::vector<double> rgb, opacity;
  for (const lao::ColorPoint& p : vp.color.points) rgb.insert(rgb.end(), {p.x, p.rgb.r, p.rgb.g, p.rgb.b});
  for (const lao::ScalarPoint& p : vp.scalarOpacity.points)
    opacity.insert(opacity.end(), {p.x, p.y, 0.5, 0.0});
  vtkSMPropertyHelper(lut, "AutomaticRescaleRangeMode").Set(-1); // "Never"
  vtkSMPropertyHelper(lut, "ColorSpace").Set(0); // RGB, as the preset (ParaView's default: Diverging)
  vtkSMPropertyHelper(lut, "RGBPoints").Set(rgb.data(), static_cast<unsigned>(rgb.size()));
  vtkSMPropertyHelper(lut, "ScalarRangeInitialized").Set(1);
  vtkSMPropertyHelper(pwf, "Points").Set(opacity.data(), static_cast<unsigned>(opacity.size()));
  vtkSMPropertyHelper(pwf, "ScalarRangeInitialized").Set(1);
  lut->UpdateVTKObjects();
  pwf->UpdateVTKObjects();
  vtkSMPropertyHelper(rep, "Ambient").Set(vp.ambient);
  vtkSMPropertyHelper(rep, "Diffuse").Set(vp.diffuse);
  vtkSMPropertyHelper(rep, "Specular").Set(vp.specular);
  vtkSMPropertyHelper(rep, "SpecularPower").Set(vp.specularPower);
  rep->UpdateVTKObjects();
}

// From the front and 35 degrees above, parallel (the orbits stay in view), fitted to the data by ParaView.
void setCamera(vtkSMRenderViewProxy* view, const double b[6]) {
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const double e = 35.0 * M_PI / 180.0, d = 1000.0;
  const double position[3] = {c[0], c[1] - d * std::cos(e), c[2] + d * std::sin(e)}; // LPS: anterior is -y
  const double up[3] = {0.0, std::sin(e), std::cos(e)};
  vtkSMPropertyHelper(view, "CameraPosition").Set(position, 3);
  vtkSMPropertyHelper(view, "CameraFocalPoint").Set(c, 3);
  vtkSMPropertyHelper(view, "CameraViewUp").Set(up, 3);
  vtkSMPropertyHelper(view, "CameraParallelProjection").Set(1);
  view->UpdateVTKObjects();
  view->ResetCamera(const_cast<double*>(b));
}

// Where a point (ParaView's world: the phantom's LPS) lands in the captured image.
void project(vtkSMRenderViewProxy* view, const double p[3], int* x, int* y) {
  vtkRenderer* r = vtkPVRenderView::SafeDownCast(view->GetClientSideView())->GetRenderer();
  r->SetWorldPoint(p[0], p[1], p[2], 1.0);
  r->WorldToDisplay();
  *x = static_cast<int>(std::lround(r->GetDisplayPoint()[0]));
  *y = static_cast<int>(std::lround(r->GetDisplayPoint()[1]));
}

vtkSmartPointer<vtkImageData> capture(vtkSMRenderViewProxy* view, vtkSMProxy* rep, double exposure,
                                      bool lit) {
  vtkSMPropertyHelper(rep, "LAOExposure").Set(exposure);
  vtkSMPropertyHelper(rep, "LAOLighting").Set(lit ? 1 : 0);
  rep->UpdateVTKObjects();
  return vtkSMSaveScreenshotProxy::CaptureImage(view, vtkVector2i(kSize, kSize));
}

vtkSmartPointer<vtkSMSourceProxy> newSource(vtkSMParaViewPipelineController* controller,
                                            vtkSMSessionProxyManager* pxm, const char* group,
                                            const char* name) {
  vtkSmartPointer<vtkSMSourceProxy> p;
  p.TakeReference(vtkSMSourceProxy::SafeDownCast(pxm->NewProxy(group, name)));
  if (p) controller->PreInitializeProxy(p);
  return p;
}

// The phantom through ParaView's NRRD reader and LAO Light (its defaults: ct-bone's main TF); null on
// failure.
vtkSmartPointer<vtkSMSourceProxy> pipeline(vtkSMParaViewPipelineController* controller,
                                           vtkSMSessionProxyManager* pxm, const std::string& phantom) {
  lao::paraview::test::writePhantom(kPhantom, phantom);
  auto reader = newSource(controller, pxm, "sources", "NrrdReader");
  check(reader != nullptr, "a NrrdReader proxy is made");
  if (!reader) return nullptr;
  vtkSMPropertyHelper(reader, "FileName").Set(phantom.c_str());
  controller->PostInitializeProxy(reader);
  reader->UpdateVTKObjects();
  controller->RegisterPipelineProxy(reader, "Phantom");
  reader->UpdatePipeline();
  auto light = newSource(controller, pxm, "filters", "LAOLight");
  check(light != nullptr, "an LAOLight proxy is made");
  if (!light) return nullptr;
  vtkSMPropertyHelper(light, "Input").Set(reader, 0);
  controller->PostInitializeProxy(light);
  light->UpdateVTKObjects();
  controller->RegisterPipelineProxy(light, "LAOLight1");
  light->UpdatePipeline();
  check(light->GetDataInformation(0)->GetArrayInformation("LAOLight", vtkDataObject::POINT) != nullptr,
        "LAO Light's output has LAOLight");
  return light;
}

vtkSmartPointer<vtkSMRenderViewProxy> renderView(vtkSMParaViewPipelineController* controller,
                                                 vtkSMSessionProxyManager* pxm) {
  vtkSmartPointer<vtkSMRenderViewProxy> view;
  view.TakeReference(vtkSMRenderViewProxy::SafeDownCast(pxm->NewProxy("views", "RenderView")));
  check(view != nullptr, "a RenderView proxy is made");
  if (!view) return nullptr;
  controller->InitializeProxy(view);
  const int size[2] = {kSize, kSize};
  vtkSMPropertyHelper(view, "ViewSize").Set(size, 2);
  vtkSMPropertyHelper(view, "OrientationAxesVisibility").Set(0);
  if (view->GetProperty("UseColorPaletteForBackground"))
    vtkSMPropertyHelper(view, "UseColorPaletteForBackground").Set(0);
  const double black[3] = {0.0, 0.0, 0.0};
  vtkSMPropertyHelper(view, "Background").Set(black, 3);
  view->UpdateVTKObjects();
  controller->RegisterViewProxy(view);
  return view;
}

// The light's darkening of the view into the skull through the orbits, against the open forehead.
void checkDarkening(vtkSMRenderViewProxy* view, vtkSMProxy* rep, const double b[6],
                    const std::string& prefix) {
  vtkSmartPointer<vtkImageData> lit = capture(view, rep, kDimExposure, true);
  vtkSmartPointer<vtkImageData> unlit = capture(view, rep, kDimExposure, false);
  writePNG(lit, prefix + "-lit-dim.png");
  writePNG(unlit, prefix + "-unlit-dim.png");
  // The phantom's points (LPS mm about its centre), as LAOParaViewComposite places them.
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const double orbits[2][3] = {{c[0] - 32, c[1] - 80, c[2] - 10}, {c[0] + 32, c[1] - 80, c[2] - 10}};
  const double forehead[3] = {c[0], c[1] - 80, c[2] + 45};
  const int r = 6;
  double litOrbit = 0.0, unlitOrbit = 0.0;
  int x, y;
  for (const auto& o : orbits) {
    project(view, o, &x, &y);
    litOrbit += luminance(lit, x, y, r) / 2.0;
    unlitOrbit += luminance(unlit, x, y, r) / 2.0;
  }
  project(view, forehead, &x, &y);
  const double litForehead = luminance(lit, x, y, r), unlitForehead = luminance(unlit, x, y, r);
  const double orbitRatio = unlitOrbit / std::max(litOrbit, 1e-3);
  const double foreheadRatio = unlitForehead / std::max(litForehead, 1e-3);
  char line[256];
  std::snprintf(line, sizeof line, "orbits: luminance LAO %.1f, light 1 %.1f: x%.2f (need >= %.1f)", litOrbit,
                unlitOrbit, orbitRatio, kMinOrbitBrightening);
  check(orbitRatio >= kMinOrbitBrightening, line);
  std::snprintf(line, sizeof line,
                "forehead (pixel %d,%d): luminance LAO %.1f, light 1 %.1f: x%.2f; orbits darkened x%.2f more "
                "(need >= %.2f)",
                x, y, litForehead, unlitForehead, foreheadRatio, orbitRatio / std::max(foreheadRatio, 1e-3),
                kMinCavityDarkening);
  check(orbitRatio / std::max(foreheadRatio, 1e-3) >= kMinCavityDarkening, line);
}

// LAO Light's clip plane cuts the drawing as well as the light: keep x >= centre (LPS). Seen from the
// front, a point 40 mm to the removed side shows the background, its mirror image stays drawn (both drawn
// before the cut).
void checkClipping(vtkSMRenderViewProxy* view, vtkSMProxy* rep, vtkSMSourceProxy* light, const double b[6],
                   const std::string& prefix) {
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  const double removed[3] = {c[0] - 40, c[1], c[2] + 20}, kept[3] = {c[0] + 40, c[1], c[2] + 20};
  auto sides = [&](vtkImageData* image, double* lumRemoved, double* lumKept) {
    int x, y;
    project(view, removed, &x, &y);
    *lumRemoved = luminance(image, x, y, 4);
    project(view, kept, &x, &y);
    *lumKept = luminance(image, x, y, 4);
  };
  double before[2], after[2];
  sides(capture(view, rep, 2.0, true), &before[0], &before[1]);
  const std::string plane =
      "6 " + std::to_string(c[0]) + " " + std::to_string(c[1]) + " " + std::to_string(c[2]) + " 1 0 0";
  vtkSMPropertyHelper(light, "ClipPlanes").Set(plane.c_str());
  light->UpdateVTKObjects();
  light->UpdatePipeline();
  vtkSmartPointer<vtkImageData> cut = capture(view, rep, 2.0, true);
  writePNG(cut, prefix + "-clipped.png");
  sides(cut, &after[0], &after[1]);
  char line[256];
  std::snprintf(line, sizeof line, "before the cut both sides are drawn: luminance %.1f and %.1f (need > 8)",
                before[0], before[1]);
  check(before[0] > 8.0 && before[1] > 8.0, line);
  std::snprintf(line, sizeof line,
                "clip plane x >= %.1f: the removed side shows the background (luminance %.1f, need < 2), the "
                "kept side is drawn (%.1f, need > 8) (%s-clipped.png)",
                c[0], after[0], after[1], prefix.c_str());
  check(after[0] < 2.0 && after[1] > 8.0, line);
}

// As a pvserver's client: the server has several ranks, its first lit only its piece, and the frame was
// drawn on the server (remote rendering: each rank its piece, IceT composites), not by the client.
void checkServerSide(vtkSMSession* session, vtkSMRenderViewProxy* view, vtkSMSourceProxy* light) {
  const int ranks = session->GetNumberOfProcesses(vtkPVSession::DATA_SERVER);
  light->UpdatePropertyInformation();
  const vtkIdType own = vtkSMPropertyHelper(light, "OwnVoxels").GetAsIdType();
  int e[6];
  light->GetDataInformation(0)->GetExtent(e);
  const vtkIdType total = vtkIdType(e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1);
  check(ranks > 1 && own > 0 && own < total, "the server has " + std::to_string(ranks) +
                                                 " ranks; its first lit " + std::to_string(own) + " of " +
                                                 std::to_string(total) + " voxels");
  auto* rv = vtkPVRenderView::SafeDownCast(view->GetClientSideView());
  check(rv && rv->GetUseDistributedRenderingForRender(),
        "the frame was drawn on the server (remote rendering)");
}

void run(vtkSMSession* session, bool remote, const char* plugin, const std::string& phantom,
         const std::string& prefix) {
  vtkNew<vtkSMParaViewPipelineControllerWithRendering> controller;
  controller->InitializeSession(session);
  vtkSMSessionProxyManager* pxm = session->GetSessionProxyManager();
  // Connected to a pvserver: on its ranks too, as the GUI's plugin manager loads a REQUIRED_ON_SERVER one.
  vtkSMPluginManager* plugins = vtkSMProxyManager::GetProxyManager()->GetPluginManager();
  const bool loaded =
      plugins->LoadLocalPlugin(plugin) && (!remote || plugins->LoadRemotePlugin(plugin, session));
  check(loaded,
        std::string("the plugin loads") + (remote ? " on the client and the server: " : ": ") + plugin);
  check(pxm->HasDefinition("representations", "LAOVolumeRepresentation"),
        "the LAOVolumeRepresentation proxy is defined");
  auto light = loaded ? pipeline(controller, pxm, phantom) : nullptr;
  auto view = light ? renderView(controller, pxm) : nullptr;
  if (!view) return;

  vtkSMProxy* rep = controller->Show(light, 0, view);
  check(rep != nullptr, "LAO Light's output is shown in the render view");
  if (!rep) return;
  check(vtkSMRepresentationProxy::SetRepresentationType(rep, "LAO Volume"),
        "Representation = \"LAO Volume\"");
  auto* composite = vtkCompositeRepresentation::SafeDownCast(rep->GetClientSideObject());
  vtkObjectBase* active = composite ? composite->GetActiveRepresentation() : nullptr;
  check(active && std::string(active->GetClassName()) == "vtkLAOVolumeRepresentation",
        std::string("the active representation is a vtkLAOVolumeRepresentation (") +
            (active ? active->GetClassName() : "none") + ")");
  double bounds[6];
  light->GetDataInformation(0)->GetBounds(bounds);
  setCamera(view, bounds);
  // With no colour array picked and the default "LAO Transfer Function" (LAO Light's): the CT is LAO
  // Light's active scalars and the main TF the one it recorded (ct-bone).
  vtkSmartPointer<vtkImageData> own = capture(view, rep, 2.0, true);
  writePNG(own, prefix + "-light-tf.png");
  check(coverage(own) > 0.05, "drawn with no colour array picked: " + std::to_string(100.0 * coverage(own)) +
                                  "% of the image (" + prefix + "-light-tf.png)");

  // ParaView's colour map route: the CT array as the colour array (ParaView picks one itself only for its
  // own type "Volume") and ct-bone as its colour map and opacity function: the same TF, so the same image.
  const char* ct = vtkSMPropertyHelper(light, "SelectInputScalars").GetAsString(4);
  check(vtkSMPVRepresentationProxy::SetScalarColoring(rep, ct, vtkDataObject::POINT),
        std::string("coloured by the CT array '") + (ct ? ct : "") + "'");
  setMainTF(rep);
  vtkSMPropertyHelper(rep, "LAOTransferFunction").Set(1);
  vtkSmartPointer<vtkImageData> image = capture(view, rep, 2.0, true);
  writePNG(image, prefix + ".png");
  const double covered = coverage(image);
  check(covered > 0.05, "the image is not empty: " + std::to_string(100.0 * covered) + "% of it is drawn (" +
                            prefix + ".png)");
  const double same = psnr(own, image);
  check(same >= 40.0,
        "LAO Light's recorded TF and the same TF as ParaView's colour map draw the same image: " +
            std::to_string(same) + " dB (need >= 40)");
  checkDarkening(view, rep, bounds, prefix);
  checkClipping(view, rep, light, bounds, prefix);
  if (remote) checkServerSide(session, view, light);
}
} // namespace

int main(int argc, char** argv) {
  const bool remote = argc == 6 && std::string(argv[4]) == "--server";
  if (argc != 4 && !remote) {
    std::fprintf(stderr,
                 "usage: LAOParaViewRepresentation PLUGIN PHANTOM.nrrd PREFIX [--server HOST:PORT]\n");
    return 2;
  }
  // As LAOParaViewPluginState: no user settings, and ParaView sees none of our arguments.
  vtkInitializationHelper::SetLoadSettingsFilesDuringInitialization(false);
  char* paraviewArgv[] = {argv[0], nullptr};
  if (!vtkInitializationHelper::Initialize(1, paraviewArgv, vtkProcessModule::PROCESS_CLIENT)) {
    std::fprintf(stderr, "LAOParaViewRepresentation: ParaView did not initialise\n");
    return 1;
  }
  vtkProcessModule* pm = vtkProcessModule::GetProcessModule();
  vtkSmartPointer<vtkSMSession> session;
  if (remote) { // a pvserver (with-pvserver.sh: mpiexec -n N pvserver): it draws, IceT composites its ranks
    const std::string server = argv[5];
    const std::size_t colon = server.rfind(':');
    const vtkIdType id = colon == std::string::npos
                             ? 0
                             : vtkSMSession::ConnectToRemote(server.substr(0, colon).c_str(),
                                                             std::atoi(server.c_str() + colon + 1));
    session = vtkSMSession::SafeDownCast(pm->GetSession(id));
    check(session != nullptr, "connected to the pvserver at " + server);
  } else {
    session = vtkSmartPointer<vtkSMSession>::New(); // builtin: client and server in this process
    pm->RegisterSession(session);
  }
  if (session) {
    run(session, remote, argv[1], argv[2], argv[3]);
    session->GetSessionProxyManager()->UnRegisterProxies();
    pm->UnRegisterSession(session);
  }
  session = nullptr;
  vtkInitializationHelper::Finalize();
  std::printf("%s\n", failures ? "FAIL" : "PASS");
  return failures ? 1 : 0;
}
