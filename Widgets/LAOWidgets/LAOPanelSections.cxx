// LAOPanel: the LAO controls (radius, ray set, offset, directional weighting, clip mode), multiresolution,
// engine and rendering, and the controls the field table makes.
#include "LAOWidgets/LAOPanel.h"

#include "LAOCore/ParameterTable.h"
#include "LAOCore/RayDirections.h"
#include "LAOWidgets/ParametersModel.h"

#include <QCheckBox>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QSpinBox>
#include <QVBoxLayout>

#include <glm/glm.hpp>

#include <cmath>

namespace lao::widgets {

namespace {
// Light directions in LPS (LAOParameters::weightDirection): +x left, +y posterior, +z superior.
struct NamedDirection {
  const char* name;
  glm::dvec3 v;
};
const NamedDirection kDirections[] = {{"superior", {0, 0, 1}},  {"inferior", {0, 0, -1}},
                                      {"anterior", {0, -1, 0}}, {"posterior", {0, 1, 0}},
                                      {"left", {1, 0, 0}},      {"right", {-1, 0, 0}}};
constexpr int kDirectionCount = 6;

int namedDirection(const glm::dvec3& v) {
  const double len = glm::length(v);
  if (!(len > 0.0)) return -1;
  for (int i = 0; i < kDirectionCount; ++i)
    if (glm::length(v / len - kDirections[i].v) < 1e-9) return i;
  return -1;
}

QLabel* infoLabel(const char* name) {
  auto* label = new QLabel;
  label->setObjectName(name);
  label->setWordWrap(true);
  label->setStyleSheet("color: #555;");
  return label;
}

// Long item texts must not set the panel's width (Slicer's module panels are narrow).
QComboBox* combo(const char* name) {
  auto* box = new QComboBox;
  box->setObjectName(name);
  box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  box->setMinimumContentsLength(8);
  return box;
}

QFormLayout* form(QWidget* body) {
  auto* f = new QFormLayout(body);
  f->setContentsMargins(0, 0, 0, 0);
  f->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  return f;
}
} // namespace

namespace {
// The largest value a spin box shows for an unbounded end.
constexpr double kSpinMax = 1e7;

QString tip(const ParameterField& f) {
  return QString::fromStdString(fieldHelp(f));
}

// A spin box's range: the row's (offset's upper end follows the radius), with the special value just below
// it shown by its name ("auto", "off").
void setSpinRange(QAbstractSpinBox* box, const ParameterField& f, const Settings& s) {
  const Range r = fieldRange(f, s);
  const double lo = std::max(r.lo, -kSpinMax), hi = std::min(r.hi, kSpinMax);
  const double step = f.widget.step > 0 ? f.widget.step : 1.0;
  const double min = f.special.name ? std::min(lo, f.special.value) : lo;
  if (auto* i = qobject_cast<QSpinBox*>(box)) i->setRange(static_cast<int>(min), static_cast<int>(hi));
  if (auto* d = qobject_cast<QDoubleSpinBox*>(box)) {
    // A double row's special value sits one step below the range (light LOD's -1 shows as "off" at -step).
    d->setRange(f.special.name ? lo - step : (r.loOpen ? lo + std::pow(10.0, -f.widget.decimals) : lo), hi);
  }
}

// The value a control shows for the row (double rows: the special value at the box's minimum).
double shownValue(const ParameterField& f, const Settings& s, const QDoubleSpinBox* d) {
  const double v = numericValue(f, s);
  return d && f.isSpecial(v) ? d->minimum() : v;
}
} // namespace

QWidget* LAOPanel::makeControl(const ParameterField& f) {
  QWidget* w = nullptr;
  auto edit = [this, &f](double v) {
    if (refreshing_) return;
    Settings s = model_->settings();
    if (f.kind() == FieldKind::Double && f.special.name && v < fieldRange(f, s).lo) v = f.special.value;
    setNumericValue(f, s, v);
    showStatus(model_->editSettings(s));
  };
  switch (f.widget.kind) {
  case WidgetKind::Combo: {
    QComboBox* box = combo(f.key);
    const EnumRef& e = std::get<EnumRef>(f.slot);
    for (int i = 0; i < e.count; ++i) box->addItem(QString::fromUtf8(e.names[i]));
    connect(box, qOverload<int>(&QComboBox::activated), this, edit);
    w = box;
    break;
  }
  case WidgetKind::Check: {
    auto* box = new QCheckBox(f.isLAO() ? tr("Enabled") : tr(f.widget.label));
    box->setObjectName(f.key);
    connect(box, &QCheckBox::toggled, this, [edit](bool on) { edit(on ? 1.0 : 0.0); });
    w = box;
    break;
  }
  default: {
    QAbstractSpinBox* box = nullptr;
    if (f.kind() == FieldKind::Int) {
      auto* i = new QSpinBox;
      i->setSingleStep(std::max(1, static_cast<int>(f.widget.step)));
      connect(i, qOverload<int>(&QSpinBox::valueChanged), this, edit);
      box = i;
    } else {
      auto* d = new QDoubleSpinBox;
      d->setDecimals(f.widget.decimals);
      d->setSingleStep(f.widget.step);
      if (*f.unit) d->setSuffix(QString(" ") + f.unit);
      connect(d, qOverload<double>(&QDoubleSpinBox::valueChanged), this, edit);
      box = d;
    }
    if (f.special.name) box->setSpecialValueText(tr(f.special.name));
    box->setObjectName(f.key);
    box->setKeyboardTracking(false); // one edit per Enter, focus loss or arrow step
    setSpinRange(box, f, model_->settings());
    w = box;
  }
  }
  w->setToolTip(tip(f));
  controls_.push_back({&f, w});
  return w;
}

QWidget* LAOPanel::fieldControl(const char* key) const {
  for (const Control& c : controls_)
    if (std::string(c.field->key) == key) return c.widget;
  return nullptr;
}

// A form row per table row that `wanted` picks and that has no control yet, labelled by the row's hint.
void LAOPanel::addRows(QFormLayout* f, bool (*wanted)(const ParameterField&)) {
  for (const ParameterField& field : parameterFields())
    if (wanted(field) && (field.frontEnds & frontEnd_) && !fieldControl(field.key)) {
      QWidget* w = makeControl(field);
      if (field.widget.kind == WidgetKind::Check)
        f->addRow(w);
      else
        f->addRow(tr(field.widget.label), w);
    }
}

void LAOPanel::refreshControls() {
  const Settings& s = model_->settings();
  for (const Control& c : controls_) {
    const ParameterField& f = *c.field;
    if (auto* box = qobject_cast<QComboBox*>(c.widget))
      box->setCurrentIndex(static_cast<int>(numericValue(f, s)));
    if (auto* box = qobject_cast<QCheckBox*>(c.widget)) box->setChecked(numericValue(f, s) != 0.0);
    if (auto* box = qobject_cast<QAbstractSpinBox*>(c.widget)) setSpinRange(box, f, s);
    if (auto* box = qobject_cast<QSpinBox*>(c.widget)) box->setValue(static_cast<int>(numericValue(f, s)));
    if (auto* box = qobject_cast<QDoubleSpinBox*>(c.widget)) box->setValue(shownValue(f, s, box));
  }
  // Light LOD and the budget only apply to auto multiresolution.
  const bool autoLOD = s.lodMode == LODMode::Auto;
  budget_->setEnabled(autoLOD);
  if (QWidget* light = fieldControl("lightLOD")) light->setEnabled(autoLOD);
}

QWidget* LAOPanel::buildLAOControls() {
  auto* group = new QWidget;
  QFormLayout* f = form(group);
  radius_ = qobject_cast<QDoubleSpinBox*>(makeControl(parameterField("radius")));
  f->addRow(tr(parameterField("radius").widget.label), radius_);

  auto* rays = new QHBoxLayout;
  family_ = qobject_cast<QComboBox*>(makeControl(parameterField("rayFamily")));
  level_ = qobject_cast<QSpinBox*>(makeControl(parameterField("subdivision")));
  rayCount_ = new QLabel;
  rayCount_->setObjectName("rayCount");
  rayCount_->setMinimumWidth(56);
  rays->addWidget(family_, 1);
  rays->addWidget(level_);
  rays->addWidget(rayCount_);
  f->addRow(tr(parameterField("rayFamily").widget.label), rays);

  offset_ = qobject_cast<QDoubleSpinBox*>(makeControl(parameterField("offset")));
  f->addRow(tr(parameterField("offset").widget.label), offset_);

  auto* weighting = new QHBoxLayout;
  bias_ = qobject_cast<QDoubleSpinBox*>(makeControl(parameterField("weightBias")));
  direction_ = combo("weightDirection");
  for (const NamedDirection& dir : kDirections) direction_->addItem(tr("from %1").arg(tr(dir.name)));
  direction_->setToolTip(tip(parameterField("weightDirection")));
  weighting->addWidget(bias_);
  weighting->addWidget(direction_, 1);
  f->addRow(tr(parameterField("weightBias").widget.label), weighting);

  clipMode_ = qobject_cast<QComboBox*>(makeControl(parameterField("clipMode")));
  f->addRow(tr(parameterField("clipMode").widget.label), clipMode_);
  // The LAO rows without a place above (the LAO step, the opacity unit, any row added to the table).
  addRows(f, [](const ParameterField& r) {
    return r.isLAO() && (r.widget.kind == WidgetKind::Spin || r.widget.kind == WidgetKind::Combo);
  });
  return section(tr("Local ambient occlusion"), group, true);
}

QWidget* LAOPanel::buildLODAndEngine() {
  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);

  auto* lodGroup = new QWidget;
  QFormLayout* f = form(lodGroup);
  addRows(f, [](const ParameterField& r) { return r.group == FieldGroup::LOD; });
  lodMode_ = qobject_cast<QComboBox*>(fieldControl("multiresolution"));
  budget_ = qobject_cast<QDoubleSpinBox*>(fieldControl("multiresolutionBudgetMB"));
  lodInfo_ = infoLabel("lodInfo");
  f->addRow(lodInfo_);
  layout->addWidget(section(tr("Multiresolution"), lodGroup, false));

  auto* engineGroup = new QWidget;
  QFormLayout* g = form(engineGroup);
  addRows(g, [](const ParameterField& r) { return r.group == FieldGroup::Engine; });
  engine_ = qobject_cast<QComboBox*>(fieldControl("engine"));
  engineInfo_ = infoLabel("engineInfo");
  g->addRow(engineInfo_);
  layout->addWidget(section(tr("Engine"), engineGroup, false));
  return box;
}

QWidget* LAOPanel::buildRendering() {
  auto* group = new QWidget;
  QFormLayout* f = form(group);
  addRows(f, [](const ParameterField& r) {
    return r.group == FieldGroup::Render || r.group == FieldGroup::Input;
  });
  return section(tr("Rendering"), group, false);
}

void LAOPanel::connectLAOControls() {
  connect(direction_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    if (i >= kDirectionCount) return; // the "custom" entry shows a direction set elsewhere
    LAOParameters p = model_->parameters();
    p.weightDirection = kDirections[i].v;
    showStatus(model_->editParameters(p));
  });
}

void LAOPanel::refreshLAOControls() {
  const LAOParameters& p = model_->parameters();
  const auto count = rayDirections(p.rayFamily, p.subdivision).size();
  rayCount_->setText(count == 1 ? tr("1 ray") : tr("%1 rays").arg(count));
  const int named = namedDirection(p.weightDirection);
  while (direction_->count() > kDirectionCount) direction_->removeItem(kDirectionCount);
  if (named >= 0) {
    direction_->setCurrentIndex(named);
  } else {
    const glm::dvec3& v = p.weightDirection;
    direction_->addItem(
        tr("custom (%1, %2, %3)").arg(v.x, 0, 'g', 3).arg(v.y, 0, 'g', 3).arg(v.z, 0, 'g', 3));
    direction_->setCurrentIndex(kDirectionCount);
  }
}

void LAOPanel::setLODInfo(const QString& text) {
  lodInfo_->setText(text);
}
void LAOPanel::setEngineInfo(const QString& text) {
  engineInfo_->setText(text);
}

} // namespace lao::widgets
