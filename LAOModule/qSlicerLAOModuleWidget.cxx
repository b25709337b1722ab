#include "qSlicerLAOModuleWidget.h"
#include "ui_qSlicerLAOModuleWidget.h"

// LAO includes
#include "Classification.h"
#include "LAOPanel.h"
#include "ParametersModel.h"
#include "Presets.h"
#include "VTKAdapters.h"
#include <vtkMRMLLAOParametersNode.h>
#include <vtkSlicerLAOLogic.h>

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLVolumePropertyNode.h>

// VTK includes
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>
#include <vtkWeakPointer.h>

// Qt includes
#include <QSignalBlocker>
#include <QTimer>

// STD includes
#include <algorithm>
#include <exception>

//-----------------------------------------------------------------------------
class qSlicerLAOModuleWidgetPrivate : public Ui_qSlicerLAOModuleWidget {
public:
  vtkWeakPointer<vtkMRMLLAOParametersNode> ParameterNode;
  vtkWeakPointer<vtkMRMLVolumePropertyNode> PropertyNode;
  lao::widgets::ParametersModel* Model = nullptr;
  lao::widgets::LAOPanel* Panel = nullptr;
  QTimer* Timer = nullptr;
  vtkSlicerLAOLogic* logic(qSlicerLAOModuleWidget* w) const {
    return vtkSlicerLAOLogic::SafeDownCast(w->logic());
  }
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

  // The TF editors and LAO controls of the standalone viewer, on the same model type.
  d->Model = new lao::widgets::ParametersModel(this);
  d->Panel = new lao::widgets::LAOPanel(d->Model, d->PanelContainer);
  d->PanelLayout->addWidget(d->Panel);
  connect(d->Model, SIGNAL(parametersChanged()), this, SLOT(onPanelParametersChanged()));
  connect(d->Model, SIGNAL(volumePropertyChanged()), this, SLOT(onPanelVolumePropertyChanged()));
  connect(d->Model, SIGNAL(lodChanged()), this, SLOT(onPanelLODChanged()));
  connect(d->Model, SIGNAL(engineChanged()), this, SLOT(onPanelEngineChanged()));
  connect(d->Model, &lao::widgets::ParametersModel::editRejected, d->StatusLabel, &QLabel::setText);

  for (const std::string& name : lao::listPresetNames())
    d->PresetComboBox->addItem(QString::fromStdString(name));
  connect(d->PresetComboBox, SIGNAL(textActivated(QString)), this, SLOT(applyPreset(QString)));
  connect(d->ShowInViewsCheckBox, SIGNAL(toggled(bool)), this, SLOT(setShowInThreeDViews(bool)));

  // The scene reaches both node selectors through the .ui's mrmlSceneChanged connections.
  connect(d->ParameterNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(setParameterNode(vtkMRMLNode*)));
  connect(d->VolumeNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(onVolumeNodeChanged(vtkMRMLNode*)));

  d->Timer = new QTimer(this);
  d->Timer->setInterval(50); // each tick steps about 0.1 s: the UI stays responsive
  connect(d->Timer, SIGNAL(timeout()), this, SLOT(step()));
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
  if (vtkSlicerLAOLogic* logic = d->logic(this)) logic->SetActiveParametersNode(parameterNode);
  this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::updateWidgetFromMRML() {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLLAOParametersNode* node = d->ParameterNode;
  d->ParametersWidget->setEnabled(node != nullptr);
  if (!node) {
    d->Timer->stop();
    return;
  }
  // The main TF follows the referenced volume property node.
  vtkMRMLVolumePropertyNode* property =
      vtkMRMLVolumePropertyNode::SafeDownCast(node->GetVolumePropertyNode());
  if (property != d->PropertyNode.GetPointer()) {
    this->qvtkReconnect(d->PropertyNode.GetPointer(), property, vtkCommand::ModifiedEvent, this,
                        SLOT(updateWidgetFromMRML()));
    d->PropertyNode = property;
  }
  const QSignalBlocker blockVolume(d->VolumeNodeComboBox);
  if (vtkMRMLScalarVolumeNode* volume = node->GetVolumeNode()) d->VolumeNodeComboBox->setCurrentNode(volume);
  try {
    d->Model->setParameters(node->GetParameters());
    lao::LODOptions lod;
    lod.mode = std::string(node->GetMultiresolution()) == "auto" ? lao::LODMode::Auto : lao::LODMode::Full;
    lod.settings.budgetBytes = static_cast<std::size_t>(node->GetMultiresolutionBudgetMB() * 1048576.0);
    d->Model->setLOD(lod);
    d->Model->setEngine(lao::parseEngine(node->GetEngine()));
    if (property) d->Model->setVolumeProperty(lao::vtk::fromVTK(property->GetVolumeProperty()));
  } catch (const std::exception& e) {
    d->StatusLabel->setText(QString::fromStdString(e.what()));
  }
  d->Panel->refresh();
  const QSignalBlocker blockShow(d->ShowInViewsCheckBox);
  if (vtkSlicerLAOLogic* logic = d->logic(this))
    d->ShowInViewsCheckBox->setChecked(logic->GetShowInThreeDViews());
  d->Timer->start(); // a change: step until the logic says the light is complete
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onVolumeNodeChanged(vtkMRMLNode* node) {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLScalarVolumeNode* volume = vtkMRMLScalarVolumeNode::SafeDownCast(node);
  if (d->ParameterNode) d->ParameterNode->SetAndObserveVolumeNodeID(volume ? volume->GetID() : nullptr);
  if (!volume || !volume->GetImageData()) return;
  // The HU range and histogram behind the three TF editors.
  try {
    vtkNew<vtkMatrix4x4> ijkToRAS;
    volume->GetIJKToRASMatrix(ijkToRAS);
    const lao::Volume ct = lao::vtk::fromImageData(volume->GetImageData(), ijkToRAS);
    const lao::HURange r = lao::scalarRange(ct);
    std::vector<double> counts(256, 0.0);
    const double width = std::max(1, r.hi - r.lo);
    for (std::int16_t v : ct.voxels)
      counts[std::min<std::size_t>(255, static_cast<std::size_t>((v - r.lo) / width * 256.0))] += 1.0;
    d->Panel->setRange(r.lo, r.hi);
    d->Panel->setHistogram(counts, r.lo, r.hi);
  } catch (const std::exception& e) {
    d->StatusLabel->setText(QString::fromStdString(e.what()));
  }
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onPanelParametersChanged() {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  lao::LAOParameters p = d->Model->parameters();
  // Planes referenced as nodes stay the node's (they follow the Markups planes).
  if (d->ParameterNode->GetNumberOfClipPlaneNodes() > 0)
    p.clipPlanes = d->ParameterNode->GetParameters().clipPlanes;
  // Rejected values are reported by the node; the panel then shows what it kept.
  if (!d->ParameterNode->SetParameters(p)) this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onPanelVolumePropertyChanged() {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->PropertyNode) {
    d->StatusLabel->setText(
        tr("The parameters node references no volume property node: the main TF has nowhere to go"));
    return;
  }
  const lao::VolumeProperty& vp = d->Model->volumeProperty();
  vtkVolumeProperty* p = d->PropertyNode->GetVolumeProperty();
  const int wasModifying = d->PropertyNode->StartModify();
  lao::vtk::toVTK(vp.color, p->GetRGBTransferFunction(0));
  lao::vtk::toVTK(vp.scalarOpacity, p->GetScalarOpacity(0));
  d->PropertyNode->EndModify(wasModifying);
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onPanelLODChanged() {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  const lao::LODOptions& lod = d->Model->lod();
  const int wasModifying = d->ParameterNode->StartModify();
  d->ParameterNode->SetMultiresolution(lod.mode == lao::LODMode::Auto ? "auto" : "full");
  if (lod.settings.budgetBytes > 0)
    d->ParameterNode->SetMultiresolutionBudgetMB(lod.settings.budgetBytes / 1048576.0);
  d->ParameterNode->EndModify(wasModifying);
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onPanelEngineChanged() {
  Q_D(qSlicerLAOModuleWidget);
  if (d->ParameterNode) d->ParameterNode->SetEngine(lao::toString(d->Model->engine()));
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::applyPreset(const QString& name) {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  try {
    const lao::Preset preset = lao::findPreset(name.toStdString());
    const int wasModifying = d->ParameterNode->StartModify();
    if (preset.hasLao) d->ParameterNode->SetParameters(preset.lao);
    d->ParameterNode->EndModify(wasModifying);
    if (preset.hasVolumeProperty && d->PropertyNode) {
      d->Model->setVolumeProperty(preset.volumeProperty);
      this->onPanelVolumePropertyChanged();
    }
  } catch (const std::exception& e) {
    d->StatusLabel->setText(QString::fromStdString(e.what()));
  }
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setShowInThreeDViews(bool show) {
  Q_D(qSlicerLAOModuleWidget);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (logic && !logic->SetShowInThreeDViews(show)) d->StatusLabel->setText(QString(logic->GetLastError()));
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::step() {
  Q_D(qSlicerLAOModuleWidget);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (!logic || !logic->GetActiveParametersNode()) {
    d->Timer->stop();
    return;
  }
  const int r = logic->Step(0.1);
  d->ProgressBar->setRange(0, std::max(1, logic->GetNumberOfDirections()));
  d->ProgressBar->setValue(logic->GetNumberOfDirectionsDone());
  if (r < 0)
    d->StatusLabel->setText(QString(logic->GetLastError()));
  else
    d->StatusLabel->setText(QString(logic->GetEngineReason()));
  if (r != 0) d->Timer->stop(); // complete, or an error: wait for the next change
}
