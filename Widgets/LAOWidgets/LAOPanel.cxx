// LAOPanel: layout, the three transfer-function sections and refresh. The LAO, LOD and engine controls are
// in LAOPanelSections.cxx.
#include "LAOWidgets/LAOPanel.h"

#include "LAOCore/ParameterTable.h"
#include "LAOWidgets/ParametersModel.h"
#include "LAOWidgets/TransferFunctionEditor.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace lao::widgets {

LAOPanel::LAOPanel(ParametersModel* model, QWidget* parent, SectionMaker sections, unsigned frontEnd)
    : QWidget(parent), model_(model), sections_(std::move(sections)), frontEnd_(frontEnd) {
  refreshing_ = true; // setting up the controls' ranges is no edit (refresh() ends it)
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(6);
  layout->addWidget(buildTransferFunctions());
  layout->addWidget(buildLAOControls());
  layout->addWidget(buildLODAndEngine());
  layout->addWidget(buildRendering());
  status_ = new QLabel;
  status_->setObjectName("status");
  status_->setWordWrap(true);
  status_->setStyleSheet("color: #b00020;");
  status_->setVisible(false);
  layout->addWidget(status_);
  layout->addStretch(1);
  connectTransferFunctions();
  connectLAOControls();
  refresh();
}

LAOPanel::~LAOPanel() = default;

QWidget* LAOPanel::section(const QString& title, QWidget* body, bool expanded) const {
  if (sections_) return sections_(title, body, expanded);
  auto* group = new QGroupBox(title);
  auto* layout = new QVBoxLayout(group);
  layout->setContentsMargins(6, 6, 6, 6);
  layout->addWidget(body);
  return group;
}

namespace {
QVBoxLayout* bodyLayout(QWidget* body) {
  auto* layout = new QVBoxLayout(body);
  layout->setContentsMargins(0, 0, 0, 0);
  return layout;
}
} // namespace

QWidget* LAOPanel::buildTransferFunctions() {
  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);

  main_ = new TransferFunctionEditor(TransferFunctionEditor::Mode::ColorOpacity);
  main_->setObjectName("mainEditor");
  layout->addWidget(section(tr("Transfer function (colour, opacity)"), main_, true));

  auto* emissionBody = new QWidget;
  QVBoxLayout* emissionLayout = bodyLayout(emissionBody);
  auto* emissionRow = new QHBoxLayout;
  emissionOn_ = qobject_cast<QCheckBox*>(makeControl(parameterField("emissionEnabled")));
  gain_ = qobject_cast<QDoubleSpinBox*>(makeControl(parameterField("emissionGain")));
  emissionRow->addWidget(emissionOn_);
  emissionRow->addStretch(1);
  emissionRow->addWidget(new QLabel(tr("Gain")));
  emissionRow->addWidget(gain_);
  emissionLayout->addLayout(emissionRow);
  emission_ = new TransferFunctionEditor(TransferFunctionEditor::Mode::ColorStrength);
  emission_->setObjectName("emissionEditor");
  emissionLayout->addWidget(emission_);
  layout->addWidget(section(tr("Emission (colour, strength)"), emissionBody, false));

  auto* absorptionBody = new QWidget;
  QVBoxLayout* absorptionLayout = bodyLayout(absorptionBody);
  auto* absorptionRow = new QHBoxLayout;
  absorptionOn_ = qobject_cast<QCheckBox*>(makeControl(parameterField("absorptionEnabled")));
  sameAsMain_ = new QPushButton(tr("Same as main"));
  sameAsMain_->setObjectName("absorptionSameAsMain");
  sameAsMain_->setToolTip(tr("Copy the main opacity here as a start"));
  absorptionRow->addWidget(absorptionOn_);
  absorptionRow->addStretch(1);
  absorptionRow->addWidget(sameAsMain_);
  absorptionLayout->addLayout(absorptionRow);
  absorption_ = new TransferFunctionEditor(TransferFunctionEditor::Mode::Opacity);
  absorption_->setObjectName("absorptionEditor");
  absorptionLayout->addWidget(absorption_);
  layout->addWidget(section(tr("Absorption (opacity inside the LAO pass only)"), absorptionBody, false));
  return box;
}

void LAOPanel::connectTransferFunctions() {
  connect(main_, &TransferFunctionEditor::changed, this, [this] {
    VolumeProperty vp = model_->volumeProperty();
    vp.color = main_->colorFunction();
    vp.scalarOpacity = main_->scalarFunction();
    showStatus(model_->editVolumeProperty(vp));
  });
  connect(emission_, &TransferFunctionEditor::changed, this, [this] {
    LAOParameters p = model_->parameters();
    p.emission.color = emission_->colorFunction();
    p.emission.strength = emission_->scalarFunction();
    showStatus(model_->editParameters(p));
  });
  connect(absorption_, &TransferFunctionEditor::changed, this, [this] {
    LAOParameters p = model_->parameters();
    p.absorption.opacity = absorption_->scalarFunction();
    showStatus(model_->editParameters(p));
  });
  connect(sameAsMain_, &QPushButton::clicked, this, [this] {
    LAOParameters p = model_->parameters();
    p.absorption.opacity = model_->volumeProperty().scalarOpacity;
    showStatus(model_->editParameters(p));
  });
}

// A refused edit puts every control back to the model; an accepted one refreshes what depends on it (ray
// count, offset limit, the editors after "Same as main").
void LAOPanel::showStatus(bool accepted) {
  status_->setText(accepted ? QString() : model_->lastError());
  status_->setVisible(!accepted);
  refresh();
}

QString LAOPanel::status() const {
  return status_->text();
}

void LAOPanel::refresh() {
  refreshing_ = true;
  refreshTransferFunctions();
  refreshLAOControls();
  refreshControls();
  refreshing_ = false;
}

void LAOPanel::refreshTransferFunctions() {
  const VolumeProperty& vp = model_->volumeProperty();
  const LAOParameters& p = model_->parameters();
  // The editors keep their selection and VTK state when nothing changed (a point being dragged, the
  // numeric row's selection).
  if (!(main_->colorFunction() == vp.color && main_->scalarFunction() == vp.scalarOpacity))
    main_->setFunctions(vp.color, vp.scalarOpacity);
  if (!(emission_->colorFunction() == p.emission.color && emission_->scalarFunction() == p.emission.strength))
    emission_->setFunctions(p.emission.color, p.emission.strength);
  if (!(absorption_->scalarFunction() == p.absorption.opacity))
    absorption_->setScalarFunction(p.absorption.opacity);
}

void LAOPanel::setRange(double lo, double hi) {
  for (TransferFunctionEditor* e : {main_, emission_, absorption_}) e->setRange(lo, hi);
}

void LAOPanel::setHistogram(const std::vector<double>& counts, double lo, double hi) {
  for (TransferFunctionEditor* e : {main_, emission_, absorption_}) e->setHistogram(counts, lo, hi);
}

} // namespace lao::widgets
