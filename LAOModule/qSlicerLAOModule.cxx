#include "qSlicerLAOModule.h"
#include "qSlicerLAOModuleWidget.h"

// LAO Logic includes
#include <vtkSlicerLAOLogic.h>

//-----------------------------------------------------------------------------
qSlicerLAOModule::qSlicerLAOModule(QObject* parent) : Superclass(parent) {}

//-----------------------------------------------------------------------------
qSlicerLAOModule::~qSlicerLAOModule() = default;

//-----------------------------------------------------------------------------
QString qSlicerLAOModule::helpText() const {
  return tr("Local Ambient Occlusion (Hernell, Ljung and Ynnerman, IEEE TVCG 16(4), 2010) for direct volume "
            "rendering. Select a scalar volume and a parameter node; the radius R and the offset a (both in "
            "mm) bound the neighbourhood that occludes each voxel.");
}

//-----------------------------------------------------------------------------
QString qSlicerLAOModule::acknowledgementText() const {
  return tr("Method: F. Hernell, P. Ljung, A. Ynnerman, \"Local Ambient Occlusion in Direct Volume "
            "Rendering\", IEEE TVCG 16(4), 2010.");
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::contributors() const {
  return QStringList() << QString("LAO project contributors");
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::categories() const {
  return QStringList() << "Rendering";
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::dependencies() const {
  // The main transfer function is VolumeRendering's vtkMRMLVolumePropertyNode.
  return QStringList() << "VolumeRendering";
}

//-----------------------------------------------------------------------------
void qSlicerLAOModule::setup() {
  this->Superclass::setup();
}

//-----------------------------------------------------------------------------
qSlicerAbstractModuleRepresentation* qSlicerLAOModule::createWidgetRepresentation() {
  return new qSlicerLAOModuleWidget;
}

//-----------------------------------------------------------------------------
vtkMRMLAbstractLogic* qSlicerLAOModule::createLogic() {
  return vtkSlicerLAOLogic::New();
}
