#ifndef __vtkSlicerLAOLogic_h
#define __vtkSlicerLAOLogic_h
// Slicer-mode facade of the engine (DESIGN.md, "Layering"). For now it registers the MRML node and creates
// parameter nodes; computing LAO from the scene comes with the GL/VTK layers.

#include "vtkSlicerLAOModuleLogicExport.h"

// Slicer includes
#include <vtkSlicerModuleLogic.h>

class vtkMRMLLAOParametersNode;
class vtkMRMLScalarVolumeNode;

class VTK_SLICER_LAO_MODULE_LOGIC_EXPORT vtkSlicerLAOLogic : public vtkSlicerModuleLogic {
public:
  static vtkSlicerLAOLogic* New();
  vtkTypeMacro(vtkSlicerLAOLogic, vtkSlicerModuleLogic);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Adds a parameter node with default parameters to the scene, referencing \a volume (may be null).
  /// Returns null (and reports why) when there is no scene.
  vtkMRMLLAOParametersNode* CreateParametersNode(vtkMRMLScalarVolumeNode* volume);

protected:
  vtkSlicerLAOLogic();
  ~vtkSlicerLAOLogic() override;

  /// Called by vtkMRMLAbstractLogic each time a scene is set.
  void RegisterNodes() override;

private:
  vtkSlicerLAOLogic(const vtkSlicerLAOLogic&) = delete;
  void operator=(const vtkSlicerLAOLogic&) = delete;
};

#endif
