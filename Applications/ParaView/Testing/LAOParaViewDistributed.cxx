// Runs the LAO Light filter on every MPI rank, each on its piece of the image (piece requests through the
// executive; the filter asks for its halo), and checks every rank's light against a single process's.
//   mpiexec -n N LAOParaViewDistributed --input CT.nrrd [--phantom SIZE] [--reference LIGHT.mha]
//           [--preset P] [--radius MM] [--no-halo --expect-seams] [--no-check]
// Exit 0 when every voxel is within 1e-6 of the single-process light (with --expect-seams: when some voxel
// differs by more than 1e-3, the control that shows the halo is what makes the pieces right).
#include "TestPhantom.h"
#include "vtkLAOLightFilter.h"

#include "LAOCore/Phantom.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkMPIController.h>
#include <vtkMetaImageReader.h>
#include <vtkNew.h>
#include <vtkNrrdReader.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
#include <vtkTimerLog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <sys/resource.h>

namespace {
struct Options {
  std::string input, reference, preset = "ct-bone";
  int phantom = 0;
  double radius = 0.0;
  bool halo = true, expectSeams = false, check = true;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--input" && more)
      o.input = argv[++i];
    else if (a == "--reference" && more)
      o.reference = argv[++i];
    else if (a == "--preset" && more)
      o.preset = argv[++i];
    else if (a == "--phantom" && more)
      o.phantom = std::atoi(argv[++i]);
    else if (a == "--radius" && more)
      o.radius = std::atof(argv[++i]);
    else if (a == "--no-halo")
      o.halo = false;
    else if (a == "--expect-seams")
      o.expectSeams = true;
    else if (a == "--no-check") // a benchmark: no single-process run to compare with
      o.check = false;
    else {
      std::fprintf(stderr, "LAOParaViewDistributed: unknown argument '%s'\n", a.c_str());
      return false;
    }
  }
  return !o.input.empty();
}

// The largest difference of the LAOLight of `piece` from `whole`'s at the same voxels, and how many of its
// voxels differ by more than 1e-6.
double difference(vtkImageData* piece, vtkDataArray* mine, vtkImageData* whole, vtkDataArray* theirs,
                  vtkIdType* over) {
  int e[6];
  piece->GetExtent(e);
  double worst = 0.0;
  for (int k = e[4]; k <= e[5]; ++k)
    for (int j = e[2]; j <= e[3]; ++j)
      for (int i = e[0]; i <= e[1]; ++i) {
        int ijk[3] = {i, j, k};
        const vtkIdType a = piece->ComputePointId(ijk), b = whole->ComputePointId(ijk);
        double d = 0.0;
        for (int c = 0; c < 3; ++c)
          d = std::max(d, std::abs(mine->GetComponent(a, c) - theirs->GetComponent(b, c)));
        worst = std::max(worst, d);
        *over += d > 1e-6;
      }
  return worst;
}

// The output's field data "LAOParameters" (key, value pairs) holds the filter's LAO parameters: what the LAO
// Volume representation draws with.
bool recordsItsParameters(vtkImageData* out, vtkLAOLightFilter* f) {
  auto* a = vtkStringArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("LAOParameters"));
  int matched = 0;
  for (vtkIdType i = 0; a && i + 1 < a->GetNumberOfValues(); i += 2) {
    const char* expected = f->GetParameterText(a->GetValue(i).c_str());
    if (!expected) continue; // not a row (the attributes' format version)
    if (a->GetValue(i + 1) != expected) {
      std::fprintf(stderr, "LAOParameters: %s = '%s', the filter's is '%s'\n", a->GetValue(i).c_str(),
                   a->GetValue(i + 1).c_str(), expected);
      return false;
    }
    ++matched;
  }
  if (matched < 10) std::fprintf(stderr, "LAOParameters: %d rows in the output's field data\n", matched);
  return matched >= 10; // every LAO row: 16 today
}

vtkSmartPointer<vtkLAOLightFilter> lightFilter(const Options& o, vtkAlgorithmOutput* input) {
  auto f = vtkSmartPointer<vtkLAOLightFilter>::New();
  f->SetInputConnection(input);
  f->SetPreset(o.preset.c_str());
  if (o.radius > 0.0) f->SetRadius(o.radius);
  f->SetRequestHalo(o.halo);
  return f;
}
} // namespace

int main(int argc, char** argv) {
  vtkNew<vtkMPIController> controller;
  controller->Initialize(&argc, &argv);
  vtkMultiProcessController::SetGlobalController(controller);
  const int rank = controller->GetLocalProcessId(), ranks = controller->GetNumberOfProcesses();
  Options o;
  int ok = parse(argc, argv, o);
  if (ok && o.phantom > 0 && rank == 0) lao::paraview::test::writePhantom(o.phantom, o.input);
  controller->Barrier();

  double worst = 0.0, worstReference = 0.0;
  vtkIdType counts[5] = {0, 0, 0, 0, 0}; // own, halo, traced, voxels over 1e-6, over 1e-6 vs reference
  if (ok) {
    vtkNew<vtkNrrdReader> reader;
    reader->SetFileName(o.input.c_str());
    auto piece = lightFilter(o, reader->GetOutputPort());
    vtkNew<vtkTimerLog> timer;
    timer->StartTimer();
    piece->UpdatePiece(rank, ranks, 0);
    timer->StopTimer();
    vtkImageData* mine = piece->GetOutput();
    counts[0] = piece->GetOwnVoxels();
    counts[1] = piece->GetHaloVoxels();
    counts[2] = piece->GetTracedVoxels();
    int e[6];
    mine->GetExtent(e);
    rusage use{};
    getrusage(RUSAGE_SELF, &use);
    std::printf(
        "rank %d of %d: extent %d-%d %d-%d %d-%d, halo %d %d %d voxels, own %lld, halo %lld (%.1f%%), "
        "traced %lld, %.2f s, peak RSS %.0f MB\n",
        rank, ranks, e[0], e[1], e[2], e[3], e[4], e[5], piece->GetHalo()[0], piece->GetHalo()[1],
        piece->GetHalo()[2], static_cast<long long>(counts[0]), static_cast<long long>(counts[1]),
        100.0 * static_cast<double>(counts[1]) / std::max<double>(1.0, static_cast<double>(counts[0])),
        static_cast<long long>(counts[2]), timer->GetElapsedTime(), use.ru_maxrss / 1024.0);
    std::fflush(stdout);

    if (!o.check) ok = 2; // nothing compared
    // The single process's light: the same filter on the whole image, in this process.
    vtkNew<vtkNrrdReader> wholeReader;
    wholeReader->SetFileName(o.input.c_str());
    auto whole = lightFilter(o, wholeReader->GetOutputPort());
    if (o.check) whole->UpdatePiece(0, 1, 0);
    vtkDataArray* light = mine->GetPointData()->GetArray("LAOLight");
    vtkDataArray* single = whole->GetOutput()->GetPointData()->GetArray("LAOLight");
    if (o.check) ok = light && single && recordsItsParameters(mine, piece);
    if (ok == 1) worst = difference(mine, light, whole->GetOutput(), single, &counts[3]);
    if (ok == 1 && !o.reference.empty()) {
      vtkNew<vtkMetaImageReader> ref;
      ref->SetFileName(o.reference.c_str());
      ref->Update();
      vtkDataArray* r = ref->GetOutput()->GetPointData()->GetScalars();
      ok = r && r->GetNumberOfComponents() == 3;
      if (ok)
        worstReference = difference(mine, light, ref->GetOutput(), r, &counts[4]);
      else if (rank == 0)
        std::fprintf(stderr, "%s: expected a 3-component light volume\n", o.reference.c_str());
    }
  }

  int allOk = 0;
  double worstAll = 0.0, worstReferenceAll = 0.0;
  vtkIdType sums[5];
  controller->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
  controller->AllReduce(&worst, &worstAll, 1, vtkCommunicator::MAX_OP);
  controller->AllReduce(&worstReference, &worstReferenceAll, 1, vtkCommunicator::MAX_OP);
  controller->AllReduce(counts, sums, 5, vtkCommunicator::SUM_OP);
  bool pass = allOk != 0;
  if (rank == 0 && pass) {
    std::printf("%d ranks: own %lld voxels, halo %lld (%.1f%% of own), traced %lld", ranks,
                static_cast<long long>(sums[0]), static_cast<long long>(sums[1]),
                100.0 * static_cast<double>(sums[1]) / std::max<double>(1.0, static_cast<double>(sums[0])),
                static_cast<long long>(sums[2]));
    if (o.check)
      std::printf("; largest difference from one process %.3g (%lld voxels over 1e-6)", worstAll,
                  static_cast<long long>(sums[3]));
    if (!o.reference.empty())
      std::printf(", from `lao compute` %.3g (%lld voxels over 1e-6)", worstReferenceAll,
                  static_cast<long long>(sums[4]));
    std::printf("\n");
  }
  if (pass && o.expectSeams)
    pass = ranks > 1 && worstAll > 1e-3;
  else if (pass)
    pass = worstAll <= 1e-6 && worstReferenceAll <= 1e-6;
  if (rank == 0) std::printf("%s\n", pass ? "PASS" : "FAIL");
  controller->Finalize();
  return pass ? 0 : 1;
}
