#include "qSlicerLAOModule.h"
#include "qSlicerLAOModuleWidget.h"

// LAO Logic includes
#include <vtkSlicerLAOLogic.h>

// Qt includes
#include <QIcon>

//-----------------------------------------------------------------------------
qSlicerLAOModule::qSlicerLAOModule(QObject* parent) : Superclass(parent) {}

//-----------------------------------------------------------------------------
qSlicerLAOModule::~qSlicerLAOModule() = default;

//-----------------------------------------------------------------------------
QString qSlicerLAOModule::helpText() const {
  return tr(
      "Local Ambient Occlusion (Hernell, Ljung and Ynnerman, IEEE TVCG 16(4), 2010) for direct volume "
      "rendering. Select a scalar volume and a parameters node, pick a preset, and check \"Show with LAO\": "
      "the 3D views draw the volume with soft ambient shadows, computed progressively. The emission TF "
      "makes chosen tissue glow and light its surroundings; the absorption TF sets how strongly tissue "
      "occludes without changing how it is drawn. Markups planes referenced by the parameters node cut "
      "the volume (cropped or context mode).");
}

//-----------------------------------------------------------------------------
QString qSlicerLAOModule::acknowledgementText() const {
  return tr("Method: F. Hernell, P. Ljung, A. Ynnerman, \"Local Ambient Occlusion in Direct Volume "
            "Rendering\", IEEE TVCG 16(4), 2010.");
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::contributors() const {
  return QStringList() << QString("LAO developers");
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::categories() const {
  return QStringList() << "Rendering";
}

//-----------------------------------------------------------------------------
QStringList qSlicerLAOModule::dependencies() const {
  // The main transfer function is VolumeRendering's vtkMRMLVolumePropertyNode, LAO is drawn by its
  // displayable manager, and clip planes are Markups plane nodes.
  return QStringList() << "VolumeRendering"
                       << "Markups";
}

//-----------------------------------------------------------------------------
QIcon qSlicerLAOModule::icon() const {
  return QIcon(":/Icons/LAO.png");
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
