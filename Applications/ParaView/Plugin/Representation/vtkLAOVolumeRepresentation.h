// "LAO Volume": a CT image drawn with the project's LAO shading (lao::vtk::LAOVolume: VTK's GPU ray caster
// with the LAO replacement) in ParaView's render view. The CT is the colour array, the light the point
// array LAOLight (the LAO Light filter's output); the main TF is the light's own or the representation's
// colour map and opacity function; the light's clip planes cut the drawing. Delivery and the bounds for
// ordered compositing are vtkImageVolumeRepresentation's: each rank draws its piece, IceT blends them by
// those bounds.
#pragma once

#include "LAOParaViewRepresentationsModule.h" // export macro
#include "vtkImageVolumeRepresentation.h"

class LAOPARAVIEWREPRESENTATIONS_EXPORT vtkLAOVolumeRepresentation : public vtkImageVolumeRepresentation {
public:
  static vtkLAOVolumeRepresentation* New();
  vtkTypeMacro(vtkLAOVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request, vtkInformation* inInfo,
                         vtkInformation* outInfo) override;
  void SetVisibility(bool visible) override;

  // Off: every sample's light is 1 (unoccluded), what the view looks like without LAO.
  void SetLAOLighting(bool on);
  vtkGetMacro(LAOLighting, bool);
  // Scales the light (RenderSettings::exposure; 2 makes an open flat surface show its TF colour).
  void SetLAOExposure(double exposure);
  vtkGetMacro(LAOExposure, double);
  // The main TF drawn: 0, the one LAO Light made the light with (its output's field data LAOVolumeProperty;
  // ParaView's colour map for another source); 1, ParaView's colour map and opacity function.
  void SetLAOTransferFunction(int source);
  vtkGetMacro(LAOTransferFunction, int);

protected:
  vtkLAOVolumeRepresentation();
  ~vtkLAOVolumeRepresentation() override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;
  void UpdateMapperParameters() override;

  bool LAOLighting = true;
  double LAOExposure = 2.0;
  int LAOTransferFunction = 0;

private:
  vtkLAOVolumeRepresentation(const vtkLAOVolumeRepresentation&) = delete;
  void operator=(const vtkLAOVolumeRepresentation&) = delete;
  void UpdateLAO(vtkInformation* inInfo);
  struct Internals;
  Internals* Impl;
};
