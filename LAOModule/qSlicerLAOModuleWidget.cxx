#include "qSlicerLAOModuleWidget.h"
#include "ui_qSlicerLAOModuleWidget.h"

// LAO MRML includes
#include <vtkMRMLLAOParametersNode.h>

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>

// VTK includes
#include <vtkCommand.h>
#include <vtkWeakPointer.h>

// Qt includes
#include <QSignalBlocker>

//-----------------------------------------------------------------------------
class qSlicerLAOModuleWidgetPrivate : public Ui_qSlicerLAOModuleWidget {
public:
  vtkWeakPointer<vtkMRMLLAOParametersNode> ParameterNode;
};

//-----------------------------------------------------------------------------
qSlicerLAOModuleWidget::qSlicerLAOModuleWidget(QWidget* parent)
    : Superclass(parent), d_ptr(new qSlicerLAOModuleWidgetPrivate) {}

//-----------------------------------------------------------------------------
qSlicerLAOModuleWidget::~qSlicerLAOModuleWidget() = default;

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setup() {
  Q_D(qSlicerLAOModuleWidget);
  d->setupUi(this);
  this->Superclass::setup();

  // The scene reaches both node selectors through the .ui's mrmlSceneChanged connections.
  connect(d->ParameterNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(setParameterNode(vtkMRMLNode*)));
  connect(d->VolumeNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(onVolumeNodeChanged(vtkMRMLNode*)));
  connect(d->RadiusSpinBox, SIGNAL(valueChanged(double)), this, SLOT(onRadiusChanged(double)));
  connect(d->OffsetSpinBox, SIGNAL(valueChanged(double)), this, SLOT(onOffsetChanged(double)));
  this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setParameterNode(vtkMRMLNode* node) {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLLAOParametersNode* parameterNode = vtkMRMLLAOParametersNode::SafeDownCast(node);
  this->qvtkReconnect(d->ParameterNode.GetPointer(), parameterNode, vtkCommand::ModifiedEvent, this,
                      SLOT(updateWidgetFromMRML()));
  d->ParameterNode = parameterNode;
  // A new parameter node (e.g. just added from the selector) takes the volume already chosen.
  vtkMRMLNode* volume = d->VolumeNodeComboBox->currentNode();
  if (parameterNode && !parameterNode->GetVolumeNodeID() && volume)
    parameterNode->SetAndObserveVolumeNodeID(volume->GetID());
  this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::updateWidgetFromMRML() {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLLAOParametersNode* node = d->ParameterNode;
  d->ParametersWidget->setEnabled(node != nullptr);
  if (!node) return;

  const QSignalBlocker blockVolume(d->VolumeNodeComboBox);
  const QSignalBlocker blockRadius(d->RadiusSpinBox);
  const QSignalBlocker blockOffset(d->OffsetSpinBox);
  if (vtkMRMLScalarVolumeNode* volume = node->GetVolumeNode()) d->VolumeNodeComboBox->setCurrentNode(volume);
  d->RadiusSpinBox->setValue(node->GetParameters().radius);
  d->OffsetSpinBox->setValue(node->GetParameters().offset);
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onVolumeNodeChanged(vtkMRMLNode* volume) {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  d->ParameterNode->SetAndObserveVolumeNodeID(volume ? volume->GetID() : nullptr);
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onRadiusChanged(double radius) {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  lao::LAOParameters parameters = d->ParameterNode->GetParameters();
  parameters.radius = radius;
  // Rejected values (e.g. radius <= offset) are reported by the node; show what it kept.
  if (!d->ParameterNode->SetParameters(parameters)) this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onOffsetChanged(double offset) {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  lao::LAOParameters parameters = d->ParameterNode->GetParameters();
  parameters.offset = offset;
  if (!d->ParameterNode->SetParameters(parameters)) this->updateWidgetFromMRML();
}
