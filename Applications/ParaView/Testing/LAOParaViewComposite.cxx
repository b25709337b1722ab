// The LAO-shaded volume drawn on N MPI ranks and composited by ParaView's IceT (ordered compositing, as
// ParaView composites volumes) against the same scene drawn by one process. Every rank lights its piece
// with the LAO Light filter (UpdatePiece, with its halo) and draws the piece (CT + LAOLight) with the
// project's shading in VTK's GPU ray caster (lao::vtk::LAOVolume); rank 0 then draws the whole volume alone
// with the same camera, and the same scene with the light forced to 1.
//   mpiexec -n N xvfb-run LAOParaViewComposite --input CT.nrrd --phantom SIZE --output PREFIX
//           [--min-psnr DB]
// Exit 0 when the composited image is within --min-psnr (default 40 dB) of the single process's, and the
// light darkens the view into the skull through the orbits (kMinOrbitBrightening, kMinCavityDarkening).
// Writes PREFIX-composited.png, PREFIX-single.png and PREFIX-unlit.png.
#include "LAOImageGeometry.h"
#include "TestPhantom.h"
#include "vtkLAOLightFilter.h"

#include "LAOCore/Camera.h"
#include "LAOCore/Error.h"
#include "LAOCore/Phantom.h"
#include "LAOCore/Settings.h"
#include "LAOIO/Presets.h"
#include "LAOVTK/LAOVolumeRendering.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkBoundingBox.h>
#include <vtkCamera.h>
#include <vtkDataArray.h>
#include <vtkIceTCompositePass.h>
#include <vtkIceTSynchronizedRenderers.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkMPIController.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkOrderedCompositingHelper.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkSynchronizedRenderWindows.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVolume.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace {
constexpr int kSize = 512;
// The light forced to 1 against LAO's light, in the orbits (where the view goes into the skull): at least
// what an unoccluded half-space gives (its light is 1/2, so x2; measured x2.35), and at least 10% more than
// on the open forehead (measured x1.92, so x1.22).
constexpr double kMinOrbitBrightening = 2.0, kMinCavityDarkening = 1.1;

struct Options {
  std::string input, output;
  int phantom = 0;
  double minPSNR = 40.0;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--input" && more)
      o.input = argv[++i];
    else if (a == "--output" && more)
      o.output = argv[++i];
    else if (a == "--phantom" && more)
      o.phantom = std::atoi(argv[++i]);
    else if (a == "--min-psnr" && more)
      o.minPSNR = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "LAOParaViewComposite: unknown argument '%s'\n", a.c_str());
      return false;
    }
  }
  return !o.input.empty() && !o.output.empty();
}

using lao::paraview::geometryOf;

// The filter's output (the CT's scalars and LAOLight, both on its extent) as the engine's CT and light.
void toEngine(vtkImageData* image, lao::Volume* ct, lao::LightVolume* light) {
  const lao::Geometry g = geometryOf(image);
  vtkDataArray* hu = image->GetPointData()->GetScalars();
  vtkDataArray* l = image->GetPointData()->GetArray("LAOLight");
  if (!hu || !l || l->GetNumberOfComponents() != 3)
    throw lao::Error("LAO Light's output lacks its CT scalars or its LAOLight array");
  *ct = lao::Volume(g);
  *light = lao::LightVolume(g);
  for (std::size_t n = 0; n < ct->voxels.size(); ++n) {
    const auto id = static_cast<vtkIdType>(n);
    ct->voxels[n] = static_cast<std::int16_t>(std::lround(hu->GetTuple1(id)));
    light->voxels[n] = {l->GetComponent(id, 0), l->GetComponent(id, 1), l->GetComponent(id, 2)};
  }
}

vtkSmartPointer<vtkLAOLightFilter> lightFilter(vtkNrrdReader* reader) {
  auto f = vtkSmartPointer<vtkLAOLightFilter>::New();
  f->SetInputConnection(reader->GetOutputPort());
  f->SetPreset("ct-bone");
  return f;
}

// One piece drawn with the LAO shading: the filter's defaults for the LAO parameters (it is given no
// others), ct-bone's main TF, the project's default rendering settings.
struct Scene {
  lao::Volume ct;
  lao::LightVolume light;
  lao::vtk::LAOVolume volume;
  lao::RenderSettings rs;
  explicit Scene(vtkImageData* piece) {
    toEngine(piece, &ct, &light);
    const lao::Settings s;
    rs.shading = s.shading;
    rs.stepFactor = s.renderStep;
    rs.exposure = s.exposure;
    rs.emission = s.renderEmission;
    rs.quadraticLight = s.lightRead == lao::LightRead::Quadratic;
    rs.jitter = s.jitter;
    volume.setVolume(ct);
    volume.setTransferFunctions(lao::findPreset("ct-bone").volumeProperty, s.lao);
    volume.setShading(rs);
    volume.setLight(&light);
  }
};

// RGB, bottom row first (VTK's order).
using Image = std::vector<unsigned char>;

// From the front and 35 degrees above: the orbits stay in view, and the pieces (split along z first)
// overlap on the screen, so the order IceT blends them in matters.
void setCamera(vtkRenderer* renderer, const lao::Camera& camera, const double bounds[6]) {
  vtkCamera* c = renderer->GetActiveCamera();
  lao::vtk::applyCamera(camera, c);
  c->Elevation(35.0);
  c->OrthogonalizeViewUp();
  renderer->ResetCameraClippingRange(bounds[0], bounds[1], bounds[2], bounds[3], bounds[4], bounds[5]);
}

// Renders again and reads the frame (as OffscreenView::render does).
Image grab(vtkRenderWindow* window) {
  vtkNew<vtkWindowToImageFilter> g;
  g->SetInput(window);
  g->ReadFrontBufferOff();
  g->SetInputBufferTypeToRGB();
  g->Update();
  const auto* p = static_cast<const unsigned char*>(g->GetOutput()->GetScalarPointer());
  return Image(p, p + 3 * kSize * kSize);
}

void writePNG(const Image& rgb, const std::string& path) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(kSize, kSize, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  std::memcpy(image->GetScalarPointer(), rgb.data(), rgb.size());
  vtkNew<vtkPNGWriter> w;
  w->SetInputData(image);
  w->SetFileName(path.c_str());
  w->Write();
}

double psnr(const Image& a, const Image& b, double* worst) {
  double se = 0.0;
  *worst = 0.0;
  for (std::size_t n = 0; n < a.size(); ++n) {
    const double d = static_cast<double>(a[n]) - static_cast<double>(b[n]);
    se += d * d;
    *worst = std::max(*worst, std::abs(d));
  }
  const double mse = se / static_cast<double>(a.size());
  return mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : 99.0;
}

// Mean Rec. 709 luminance of the (2r+1)^2 pixels around display point (x, y).
double luminance(const Image& rgb, int x, int y, int r) {
  double sum = 0.0;
  int n = 0;
  for (int j = std::max(0, y - r); j <= std::min(kSize - 1, y + r); ++j)
    for (int i = std::max(0, x - r); i <= std::min(kSize - 1, x + r); ++i, ++n) {
      const unsigned char* p = &rgb[3 * (static_cast<std::size_t>(j) * kSize + i)];
      sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
  return n ? sum / n : 0.0;
}

// Where an LPS point lands in the image (display pixels, bottom row 0).
void project(vtkRenderer* renderer, const glm::dvec3& lps, int* x, int* y) {
  const glm::dvec3 ras = lao::vtk::lpsRAS(lps);
  renderer->SetWorldPoint(ras.x, ras.y, ras.z, 1.0);
  renderer->WorldToDisplay();
  const double* d = renderer->GetDisplayPoint();
  *x = static_cast<int>(std::lround(d[0]));
  *y = static_cast<int>(std::lround(d[1]));
}
// Rank 0: the same scene drawn by one process, the PSNR of the composited frame against it, and the light's
// darkening of the orbits; true when both pass.
bool compareWithOneProcess(const Options& o, const lao::Camera& camera, const double bounds[6],
                           const Image& composited, int ranks) {
  // One process: one rank's filter on the whole extent, drawn alone, the same camera and clipping range.
  vtkNew<vtkNrrdReader> wholeReader;
  wholeReader->SetFileName(o.input.c_str());
  auto single = lightFilter(wholeReader);
  single->UpdatePiece(0, 1, 0);
  Scene one(single->GetOutput());
  lao::vtk::OffscreenView oneView(kSize, kSize, glm::dvec3(0.0));
  oneView.add(one.volume);
  oneView.window()->SetMultiSamples(0); // as the composited windows
  setCamera(oneView.renderer(), camera, bounds);
  oneView.window()->Render();
  const Image reference = grab(oneView.window());
  // The light's effect, at a quarter of the exposure: at the default one the unlit skull clips to white.
  lao::RenderSettings dim = one.rs;
  dim.exposure = one.rs.exposure / 4.0;
  one.volume.setShading(dim);
  const Image lit = grab(oneView.window());
  one.volume.setLight(nullptr, 1.0f); // unlit: every sample's light 1
  const Image unlit = grab(oneView.window());
  writePNG(composited, o.output + "-composited.png");
  writePNG(reference, o.output + "-single.png");
  writePNG(lit, o.output + "-lit-dim.png");
  writePNG(unlit, o.output + "-unlit-dim.png");

  double worst = 0.0;
  const double db = psnr(composited, reference, &worst);
  // The orbits are holes through the skull's front: through them the view ends on the inside of the
  // skull's back wall, enclosed on every side. The forehead (above them) is an open convex surface.
  int ox[2], oy[2], fx, fy;
  project(oneView.renderer(), {-32.0, -80.0, -10.0}, &ox[0], &oy[0]);
  project(oneView.renderer(), {32.0, -80.0, -10.0}, &ox[1], &oy[1]);
  project(oneView.renderer(), {0.0, -80.0, 45.0}, &fx, &fy);
  const int r = 6;
  double litOrbit = 0.0, unlitOrbit = 0.0;
  for (int k = 0; k < 2; ++k) {
    litOrbit += luminance(lit, ox[k], oy[k], r) / 2.0;
    unlitOrbit += luminance(unlit, ox[k], oy[k], r) / 2.0;
  }
  const double litForehead = luminance(lit, fx, fy, r), unlitForehead = luminance(unlit, fx, fy, r);
  const double orbitRatio = unlitOrbit / std::max(litOrbit, 1e-3);
  const double foreheadRatio = unlitForehead / std::max(litForehead, 1e-3);
  const double darkening = orbitRatio / std::max(foreheadRatio, 1e-3);
  std::printf("%d ranks composited vs one process: PSNR %.2f dB (need >= %.1f), largest channel difference "
              "%.0f\n",
              ranks, db, o.minPSNR, worst);
  std::printf("orbits (pixels %d,%d and %d,%d, %dx%d each): luminance LAO %.1f, light 1 %.1f: x%.2f (need "
              ">= %.1f)\n",
              ox[0], oy[0], ox[1], oy[1], 2 * r + 1, 2 * r + 1, litOrbit, unlitOrbit, orbitRatio,
              kMinOrbitBrightening);
  std::printf("forehead (pixel %d,%d): luminance LAO %.1f, light 1 %.1f: x%.2f; orbits darkened x%.2f more "
              "(need >= %.2f)\n",
              fx, fy, litForehead, unlitForehead, foreheadRatio, darkening, kMinCavityDarkening);
  return db >= o.minPSNR && orbitRatio >= kMinOrbitBrightening && darkening >= kMinCavityDarkening;
}

// Draws, composites and compares; true on this rank when its checks pass. Every VTK object (IceT's
// communicator among them) is gone when it returns, before MPI is finalized.
bool run(vtkMPIController* controller, const Options& o) {
  const int rank = controller->GetLocalProcessId(), ranks = controller->GetNumberOfProcesses();
  int ok = 1;
  // This rank's piece, lit with its halo, and drawn in an offscreen window on this rank's X connection.
  vtkNew<vtkNrrdReader> reader;
  reader->SetFileName(o.input.c_str());
  auto piece = lightFilter(reader);
  piece->UpdatePiece(rank, ranks, 0);
  std::unique_ptr<Scene> scene;
  std::unique_ptr<lao::vtk::OffscreenView> view;
  try {
    scene = std::make_unique<Scene>(piece->GetOutput());
    view = std::make_unique<lao::vtk::OffscreenView>(kSize, kSize, glm::dvec3(0.0));
    view->add(scene->volume);
    // IceT reads the frame back with glReadPixels, which a multisampled framebuffer refuses (ParaView's
    // windows have none either).
    view->window()->SetMultiSamples(0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", rank, e.what());
    ok = 0;
  }
  int allOk = 0;
  controller->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
  if (!allOk) return false;
  int e[6];
  piece->GetOutput()->GetExtent(e);

  // Every piece's bounds in the render world (RAS: LAOVolume places the LPS volume so), for the ordering.
  double mine[6];
  std::vector<double> all(6 * static_cast<std::size_t>(ranks));
  scene->volume.volume()->GetBounds(mine);
  controller->AllGather(mine, all.data(), 6);
  std::vector<vtkBoundingBox> boxes(ranks);
  vtkBoundingBox whole;
  for (int r = 0; r < ranks; ++r) {
    boxes[r].SetBounds(all.data() + 6 * r);
    whole.AddBox(boxes[r]);
  }
  double bounds[6];
  whole.GetBounds(bounds);
  std::printf("rank %d of %d: extent %d-%d %d-%d %d-%d, bounds (RAS) %.1f %.1f %.1f %.1f %.1f %.1f\n", rank,
              ranks, e[0], e[1], e[2], e[3], e[4], e[5], mine[0], mine[1], mine[2], mine[3], mine[4],
              mine[5]);
  std::fflush(stdout);

  // ParaView's compositing: the windows render together when rank 0's renders, IceT blends the pieces in
  // the order their boxes take from the camera (volumes: back to front, no depth).
  vtkNew<vtkSynchronizedRenderWindows> syncWindows;
  syncWindows->SetRenderWindow(view->window());
  syncWindows->SetParallelController(controller);
  syncWindows->SetIdentifier(1);
  vtkNew<vtkIceTSynchronizedRenderers> syncRenderers;
  syncRenderers->SetRenderer(view->renderer());
  syncRenderers->SetParallelController(controller);
  // ParaView's default pass (opaque, translucent, volumes): without it IceT draws nothing.
  syncRenderers->SetRenderPass(nullptr);
  vtkNew<vtkOrderedCompositingHelper> order;
  order->SetBoundingBoxes(boxes);
  syncRenderers->SetOrderedCompositingHelper(order);
  syncRenderers->SetUseOrderedCompositing(true);

  // The whole volume's grid (the reader's) gives the camera, the same on every run.
  reader->UpdateInformation();
  vtkNew<vtkImageData> wholeGrid;
  wholeGrid->CopyInformationFromPipeline(reader->GetOutputInformation(0));
  int we[6];
  reader->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), we);
  wholeGrid->SetExtent(we);
  const lao::Camera camera =
      lao::Camera::fromView(lao::ViewPreset::Anterior, geometryOf(wholeGrid), lao::Projection::Orthographic);

  Image composited;
  if (rank == 0) {
    setCamera(view->renderer(), camera, bounds);
    view->window()->Render();
    vtkSynchronizedRenderers::vtkRawImage tile;
    syncRenderers->GetIceTCompositePass()->GetLastRenderedTile(tile);
    // The tile: RGBA, premultiplied, bottom row first; on the black background its RGB is the frame.
    if (tile.IsValid() && tile.GetWidth() == kSize && tile.GetHeight() == kSize) {
      vtkUnsignedCharArray* rgba = tile.GetRawPtr();
      const int comps = rgba->GetNumberOfComponents();
      composited.resize(3 * kSize * kSize);
      for (int n = 0; n < kSize * kSize; ++n)
        for (int c = 0; c < 3; ++c) composited[3 * n + c] = rgba->GetValue(comps * n + c);
    } else {
      std::fprintf(stderr, "rank 0: IceT returned no %dx%d tile\n", kSize, kSize);
      ok = 0;
    }
    controller->TriggerBreakRMIs();
  } else
    controller->ProcessRMIs();
  controller->Barrier();

  return ok != 0 && (rank != 0 || compareWithOneProcess(o, camera, bounds, composited, ranks));
}
} // namespace

int main(int argc, char** argv) {
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId();
  Options o;
  int ok = parse(argc, argv, o);
  if (ok && o.phantom > 0 && rank == 0) lao::paraview::test::writePhantom(o.phantom, o.input);
  controller->Barrier();
  int allOk = 0;
  controller->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
  if (!allOk) {
    controller->Finalize();
    return 1;
  }

  const bool pass = run(controller, o);
  int p = pass, allPass = 0;
  controller->AllReduce(&p, &allPass, 1, vtkCommunicator::MIN_OP);
  if (rank == 0) std::printf("%s\n", allPass ? "PASS" : "FAIL");
  controller->Finalize();
  return allPass ? 0 : 1;
}
