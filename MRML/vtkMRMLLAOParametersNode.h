#ifndef __vtkMRMLLAOParametersNode_h
#define __vtkMRMLLAOParametersNode_h
// MRML node holding one lao::LAOParameters. It stores nothing else of its own: read, write, copy and print
// all go through LAOParameters::toAttributes()/fromAttributes(), so they stay symmetric (DESIGN.md,
// "Why MRML is a thin adapter").

#include "vtkSlicerLAOModuleMRMLExport.h"

// MRML includes
#include <vtkMRMLNode.h>

// LAO includes
#include "LAOParameters.h"

class vtkMRMLScalarVolumeNode;

class VTK_SLICER_LAO_MODULE_MRML_EXPORT vtkMRMLLAOParametersNode : public vtkMRMLNode {
public:
  static vtkMRMLLAOParametersNode* New();
  vtkTypeMacro(vtkMRMLLAOParametersNode, vtkMRMLNode);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkMRMLNode* CreateNodeInstance() override;
  const char* GetNodeTagName() override { return "LAOParameters"; }

  /// Invalid attributes are reported and leave the previous parameters in place.
  void ReadXMLAttributes(const char** atts) override;
  void WriteXML(ostream& of, int indent) override;
  vtkMRMLCopyContentMacro(vtkMRMLLAOParametersNode);

  /// Input volume (role "volume").
  void SetAndObserveVolumeNodeID(const char* volumeNodeID);
  const char* GetVolumeNodeID();
  vtkMRMLScalarVolumeNode* GetVolumeNode();

  /// Main transfer function (role "volumeProperty"), a vtkMRMLVolumePropertyNode of the VolumeRendering
  /// module. Returned as vtkMRMLNode so that this library does not link VolumeRendering's MRML library.
  void SetAndObserveVolumePropertyNodeID(const char* volumePropertyNodeID);
  const char* GetVolumePropertyNodeID();
  vtkMRMLNode* GetVolumePropertyNode();

#ifndef __VTK_WRAP__ // lao:: types are not Python-wrappable
  const lao::LAOParameters& GetParameters() const {
    return this->Parameters;
  }
  /// Validates first; returns false (and keeps the current parameters) when validation fails.
  bool SetParameters(const lao::LAOParameters& parameters);
#endif

  static const char* VolumeReferenceRole;
  static const char* VolumePropertyReferenceRole;

protected:
  vtkMRMLLAOParametersNode();
  ~vtkMRMLLAOParametersNode() override;
  vtkMRMLLAOParametersNode(const vtkMRMLLAOParametersNode&) = delete;
  void operator=(const vtkMRMLLAOParametersNode&) = delete;

private:
  lao::LAOParameters Parameters;
};

#endif
