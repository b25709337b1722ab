#include "qSlicerLAOModuleWidget.h"
#include "ui_qSlicerLAOModuleWidget.h"

// LAO includes
#include "LAOCore/ParameterTable.h"
#include "LAOCore/VolumeStats.h"
#include "LAOIO/Presets.h"
#include "LAOVTK/VTKAdapters.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/ParametersModel.h"
#include <vtkMRMLLAOParametersNode.h>
#include <vtkSlicerLAOLogic.h>

// MRML includes
#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLVolumePropertyNode.h>

// VTK includes
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkVolumeProperty.h>
#include <vtkWeakPointer.h>

// CTK includes
#include <ctkCollapsibleButton.h>

// Qt includes
#include <QSignalBlocker>
#include <QTimer>
#include <QVBoxLayout>

// STD includes
#include <algorithm>
#include <cmath>
#include <exception>

//-----------------------------------------------------------------------------
class qSlicerLAOModuleWidgetPrivate : public Ui_qSlicerLAOModuleWidget {
public:
  vtkWeakPointer<vtkMRMLLAOParametersNode> ParameterNode;
  vtkWeakPointer<vtkMRMLVolumePropertyNode> PropertyNode;
  vtkWeakPointer<vtkMRMLScalarVolumeNode> HistogramVolume; // the volume the editors' axes show
  lao::widgets::ParametersModel* Model = nullptr;
  lao::widgets::LAOPanel* Panel = nullptr;
  QTimer* Timer = nullptr;
  vtkSlicerLAOLogic* logic(const qSlicerLAOModuleWidget* w) const {
    return vtkSlicerLAOLogic::SafeDownCast(const_cast<qSlicerLAOModuleWidget*>(w)->logic());
  }
};

namespace {
// Slicer's module panels fold their sections in ctkCollapsibleButtons.
QWidget* collapsibleSection(const QString& title, QWidget* body, bool expanded) {
  auto* button = new ctkCollapsibleButton(title);
  auto* layout = new QVBoxLayout(button);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(body);
  button->setCollapsed(!expanded);
  return button;
}
} // namespace

//-----------------------------------------------------------------------------
qSlicerLAOModuleWidget::qSlicerLAOModuleWidget(QWidget* parent)
    : Superclass(parent), d_ptr(new qSlicerLAOModuleWidgetPrivate) {}

//-----------------------------------------------------------------------------
qSlicerLAOModuleWidget::~qSlicerLAOModuleWidget() = default;

lao::widgets::LAOPanel* qSlicerLAOModuleWidget::panel() const {
  Q_D(const qSlicerLAOModuleWidget);
  return d->Panel;
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setup() {
  Q_D(qSlicerLAOModuleWidget);
  d->setupUi(this);
  this->Superclass::setup();

  // The TF editors and LAO controls of the standalone viewer, on the same model type.
  d->Model = new lao::widgets::ParametersModel(this);
  d->Panel = new lao::widgets::LAOPanel(d->Model, d->PanelContainer, collapsibleSection, lao::kSlicer);
  d->PanelLayout->addWidget(d->Panel);
  // Every row the panel edits goes to the node in one SetSettings (one Modified, one restart).
  for (const char* changed : {SIGNAL(parametersChanged()), SIGNAL(lodChanged()), SIGNAL(engineChanged()),
                              SIGNAL(settingsChanged())})
    connect(d->Model, changed, this, SLOT(onPanelSettingsChanged()), Qt::UniqueConnection);
  connect(d->Model, SIGNAL(volumePropertyChanged()), this, SLOT(onPanelVolumePropertyChanged()));
  connect(d->Model, &lao::widgets::ParametersModel::editRejected, d->StatusLabel, &QLabel::setText);

  try {
    for (const std::string& name : lao::listPresetNames())
      d->PresetComboBox->addItem(QString::fromStdString(name));
  } catch (const std::exception& e) {
    d->StatusLabel->setText(QString::fromStdString(e.what()));
  }
  d->PresetComboBox->setCurrentText("ct-bone");
  connect(d->PresetComboBox, SIGNAL(textActivated(QString)), this, SLOT(applyPreset(QString)));
  connect(d->ShowInViewsCheckBox, SIGNAL(toggled(bool)), this, SLOT(setShowInThreeDViews(bool)));

  // The scene reaches both node selectors through the .ui's mrmlSceneChanged connections.
  connect(d->ParameterNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(setParameterNode(vtkMRMLNode*)));
  connect(d->VolumeNodeComboBox, SIGNAL(currentNodeChanged(vtkMRMLNode*)), this,
          SLOT(onVolumeNodeChanged(vtkMRMLNode*)));

  d->Timer = new QTimer(this);
  d->Timer->setInterval(50); // each tick only swaps in what the worker published: the UI stays responsive
  connect(d->Timer, SIGNAL(timeout()), this, SLOT(step()));
  this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setMRMLScene(vtkMRMLScene* scene) {
  this->Superclass::setMRMLScene(scene);
  this->qvtkReconnect(scene, vtkMRMLScene::EndCloseEvent, this, SLOT(onSceneEndClose()));
}

void qSlicerLAOModuleWidget::onSceneEndClose() {
  this->setParameterNode(nullptr); // drops the node observers
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setParameterNode(vtkMRMLNode* node) {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLLAOParametersNode* parameterNode = vtkMRMLLAOParametersNode::SafeDownCast(node);
  this->qvtkReconnect(d->ParameterNode.GetPointer(), parameterNode, vtkCommand::ModifiedEvent, this,
                      SLOT(updateWidgetFromMRML()));
  d->ParameterNode = parameterNode;
  if (!parameterNode && d->PropertyNode) { // nothing to observe without a node
    this->qvtkDisconnect(d->PropertyNode.GetPointer(), vtkCommand::ModifiedEvent, this,
                         SLOT(updateWidgetFromMRML()));
    d->PropertyNode = nullptr;
  }
  vtkSlicerLAOLogic* logic = d->logic(this);
  // A new parameter node (e.g. just added from the selector) takes the volume already chosen, and a node
  // without a main TF gets the volume's (SetInputVolume).
  vtkMRMLScalarVolumeNode* volume = parameterNode ? parameterNode->GetVolumeNode() : nullptr;
  if (!volume) volume = vtkMRMLScalarVolumeNode::SafeDownCast(d->VolumeNodeComboBox->currentNode());
  if (parameterNode && volume && logic &&
      (!parameterNode->GetVolumeNodeID() || !parameterNode->GetVolumePropertyNode()) &&
      !logic->SetInputVolume(parameterNode, volume, d->PresetComboBox->currentText().toUtf8().constData()))
    d->StatusLabel->setText(QString(logic->GetLastError()));
  if (logic) logic->SetActiveParametersNode(parameterNode);
  this->updateWidgetFromMRML();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::updateWidgetFromMRML() {
  Q_D(qSlicerLAOModuleWidget);
  vtkMRMLLAOParametersNode* node = d->ParameterNode;
  d->ParametersWidget->setEnabled(node != nullptr);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (!node || !logic) {
    d->Timer->stop();
    d->ProgressBar->setValue(0);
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
  vtkMRMLScalarVolumeNode* volume = node->GetVolumeNode();
  {
    const QSignalBlocker blockVolume(d->VolumeNodeComboBox);
    d->VolumeNodeComboBox->setCurrentNode(volume);
  }
  if (volume != d->HistogramVolume.GetPointer() && volume && volume->GetImageData()) {
    // The HU range and histogram behind the three TF editors, read in place (VTK caches the range).
    vtkDataArray* scalars = volume->GetImageData()->GetPointData()->GetScalars();
    if (scalars && scalars->GetNumberOfComponents() == 1) {
      double range[2];
      scalars->GetRange(range); // VTK keeps it with the array
      const std::vector<double> counts = lao::histogram(
          static_cast<std::size_t>(scalars->GetNumberOfTuples()),
          [scalars](std::size_t i) { return scalars->GetTuple1(static_cast<vtkIdType>(i)); }, range[0],
          range[1]);
      d->Panel->setRange(range[0], range[1]);
      d->Panel->setHistogram(counts, range[0], range[1]);
    }
    d->HistogramVolume = volume;
  }
  try {
    d->Model->setSettings(node->GetSettings());
    if (property && property->GetVolumeProperty())
      d->Model->setVolumeProperty(lao::vtk::fromVTK(property->GetVolumeProperty()));
  } catch (const std::exception& e) {
    d->StatusLabel->setText(QString::fromStdString(e.what()));
  }
  d->Panel->refresh();
  {
    const QSignalBlocker blockShow(d->ShowInViewsCheckBox);
    d->ShowInViewsCheckBox->setChecked(logic->GetShowInThreeDViews());
  }
  d->ProgressBar->setRange(0, std::max(1, logic->GetNumberOfDirections()));
  d->Timer->start(); // a change: step until the logic says the light is complete
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onVolumeNodeChanged(vtkMRMLNode* node) {
  Q_D(qSlicerLAOModuleWidget);
  auto* volume = vtkMRMLScalarVolumeNode::SafeDownCast(node);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (!logic) return;
  if (!volume) {
    if (d->ParameterNode) d->ParameterNode->SetAndObserveVolumeNodeID(nullptr);
    return;
  }
  if (!d->ParameterNode) { // picking a volume is all it takes: a parameters node is made for it
    vtkMRMLLAOParametersNode* created = logic->CreateParametersNode(volume);
    if (!created) {
      d->StatusLabel->setText(QString(logic->GetLastError()));
      return;
    }
    d->ParameterNodeComboBox->setCurrentNode(created); // -> setParameterNode -> SetInputVolume
    return;
  }
  if (!logic->SetInputVolume(d->ParameterNode, volume, d->PresetComboBox->currentText().toUtf8().constData()))
    d->StatusLabel->setText(QString(logic->GetLastError()));
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::onPanelSettingsChanged() {
  Q_D(qSlicerLAOModuleWidget);
  if (!d->ParameterNode) return;
  lao::Settings s = d->Model->settings();
  // Planes referenced as nodes stay the node's (they follow the Markups planes).
  if (d->ParameterNode->GetNumberOfClipPlaneNodes() > 0)
    s.lao.clipPlanes = d->ParameterNode->GetParameters().clipPlanes;
  // Rejected values are reported by the node; the panel then shows what it kept.
  if (!d->ParameterNode->SetSettings(s)) this->updateWidgetFromMRML();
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
  MRMLNodeModifyBlocker blocker(d->PropertyNode); // one Modified for both functions
  lao::vtk::toVTK(vp.color, p->GetRGBTransferFunction(0));
  lao::vtk::toVTK(vp.scalarOpacity, p->GetScalarOpacity(0));
  d->PropertyNode->Modified();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::applyPreset(const QString& name) {
  Q_D(qSlicerLAOModuleWidget);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (!d->ParameterNode || !logic) return;
  if (!logic->ApplyPreset(d->ParameterNode, name.toUtf8().constData()))
    d->StatusLabel->setText(QString(logic->GetLastError()));
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::setShowInThreeDViews(bool show) {
  Q_D(qSlicerLAOModuleWidget);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (logic && !logic->SetShowInThreeDViews(show)) d->StatusLabel->setText(QString(logic->GetLastError()));
  if (show && logic) d->Timer->start();
}

//-----------------------------------------------------------------------------
void qSlicerLAOModuleWidget::step() {
  Q_D(qSlicerLAOModuleWidget);
  vtkSlicerLAOLogic* logic = d->logic(this);
  if (!logic || !logic->GetActiveParametersNode()) {
    d->Timer->stop();
    return;
  }
  const int r = logic->Step(0.0); // never waits: the worker computes
  d->ProgressBar->setRange(0, std::max(1, logic->GetNumberOfDirections()));
  d->ProgressBar->setValue(logic->GetNumberOfDirectionsDone());
  if (r < 0) {
    d->StatusLabel->setText(QString(logic->GetLastError()));
  } else {
    d->StatusLabel->setText(QString(logic->GetEngineReason()));
    d->Panel->setEngineInfo(QString(logic->GetEngineReason()));
    d->Panel->setLODInfo(QString(logic->GetLODSummary())); // the chosen LOD's reduction, the view's step
  }
  if (r != 0) d->Timer->stop(); // complete, or an error: wait for the next change
}
