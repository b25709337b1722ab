// LAOPanel: the LAO controls (radius, ray set, offset, directional weighting, clip mode), multiresolution
// and engine.
#include "LAOPanel.h"

#include "ParametersModel.h"
#include "RayDirections.h"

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
constexpr RayFamily kFamilies[] = {RayFamily::TetrahedronVertices, RayFamily::OctahedronVertices,
                                   RayFamily::IcosahedronVertices, RayFamily::TetrahedronFaces,
                                   RayFamily::OctahedronFaces,     RayFamily::IcosahedronFaces};
constexpr ClipMode kClipModes[] = {ClipMode::Cropped, ClipMode::Context};
constexpr Engine kEngines[] = {Engine::Auto, Engine::CPU, Engine::GL};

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

QDoubleSpinBox* doubleBox(const char* name, double lo, double hi, int decimals, double step,
                          const QString& suffix, const QString& tip) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(name);
  box->setRange(lo, hi);
  box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setSuffix(suffix);
  box->setKeyboardTracking(false); // one edit per Enter, focus loss or arrow step
  box->setToolTip(tip);
  return box;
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

QWidget* LAOPanel::buildLAOControls() {
  auto* group = new QWidget;
  QFormLayout* f = form(group);
  radius_ = doubleBox("radius", 0.1, 1000.0, 1, 1.0, tr(" mm"),
                      tr("LAO sphere radius R: how far occluding tissue is seen (Eq. 3)"));
  f->addRow(tr("Radius"), radius_);

  auto* rays = new QHBoxLayout;
  family_ = combo("rayFamily");
  for (RayFamily fam : kFamilies) family_->addItem(QString::fromUtf8(toString(fam)));
  family_->setToolTip(tr("Ray directions: vertices or face centres of a subdivided polyhedron"));
  level_ = new QSpinBox;
  level_->setObjectName("subdivision");
  level_->setRange(0, 4);
  level_->setKeyboardTracking(false);
  level_->setToolTip(tr("Subdivisions of the polyhedron (1 -> 4 triangles each)"));
  rayCount_ = new QLabel;
  rayCount_->setObjectName("rayCount");
  rayCount_->setMinimumWidth(56);
  rays->addWidget(family_, 1);
  rays->addWidget(level_);
  rays->addWidget(rayCount_);
  f->addRow(tr("Rays"), rays);

  offset_ = doubleBox("offset", 0.0, 1000.0, 2, 0.1, tr(" mm"),
                      tr("Ray start a: skips the sample's own neighbourhood (Eq. 3); below the radius"));
  f->addRow(tr("Offset"), offset_);

  auto* weighting = new QHBoxLayout;
  bias_ = doubleBox("weightBias", 0.0, 0.95, 2, 0.05, QString(),
                    tr("Directional weights 1 + bias x cos(angle to the direction); 0 = uniform (Eq. 7)"));
  direction_ = combo("weightDirection");
  for (const NamedDirection& dir : kDirections) direction_->addItem(tr("from %1").arg(tr(dir.name)));
  direction_->setToolTip(tr("Where the light comes from (patient axes)"));
  weighting->addWidget(bias_);
  weighting->addWidget(direction_, 1);
  f->addRow(tr("Directional"), weighting);

  clipMode_ = combo("clipMode");
  clipMode_->addItem(tr("cropped"));
  clipMode_->addItem(tr("context"));
  clipMode_->setToolTip(tr("cropped: removed tissue does not occlude, cut faces are lit from the open side; "
                           "context: cut faces keep the occlusion of the removed tissue"));
  f->addRow(tr("Clipping"), clipMode_);
  return section(tr("Local ambient occlusion"), group, true);
}

QWidget* LAOPanel::buildLODAndEngine() {
  auto* box = new QWidget;
  auto* layout = new QVBoxLayout(box);
  layout->setContentsMargins(0, 0, 0, 0);

  auto* lodGroup = new QWidget;
  QFormLayout* f = form(lodGroup);
  lodMode_ = combo("lodMode");
  lodMode_->addItem(tr("full resolution"));
  lodMode_->addItem(tr("auto (16\u00b3 blocks)"));
  lodMode_->setToolTip(tr("auto: each block gets a level from its TF content under the memory budget"));
  f->addRow(tr("Level of detail"), lodMode_);
  budget_ = new QSpinBox;
  budget_->setObjectName("lodBudget");
  budget_->setRange(0, 1 << 20);
  budget_->setSuffix(tr(" MB"));
  budget_->setSpecialValueText(tr("no limit"));
  budget_->setKeyboardTracking(false);
  budget_->setToolTip(tr("Memory for the packed CT and light atlases (auto only)"));
  f->addRow(tr("Budget"), budget_);
  lodInfo_ = infoLabel("lodInfo");
  f->addRow(lodInfo_);
  layout->addWidget(section(tr("Multiresolution"), lodGroup, false));

  auto* engineGroup = new QWidget;
  QFormLayout* g = form(engineGroup);
  engine_ = combo("engine");
  engine_->addItem(tr("auto"));
  engine_->addItem(tr("CPU"));
  engine_->addItem(tr("OpenGL (GPU)"));
  engine_->setToolTip(tr("auto: OpenGL unless it is a software rasterizer or light LOD is on"));
  g->addRow(tr("Compute on"), engine_);
  engineInfo_ = infoLabel("engineInfo");
  g->addRow(engineInfo_);
  layout->addWidget(section(tr("Engine"), engineGroup, false));
  return box;
}

void LAOPanel::connectLAOControls() {
  auto editDouble = [this](QDoubleSpinBox* box, double LAOParameters::*field) {
    connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this, field](double v) {
      if (refreshing_) return;
      LAOParameters p = model_->parameters();
      p.*field = v;
      showStatus(model_->editParameters(p));
    });
  };
  editDouble(radius_, &LAOParameters::radius);
  editDouble(offset_, &LAOParameters::offset);
  editDouble(bias_, &LAOParameters::weightBias);
  connect(family_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    LAOParameters p = model_->parameters();
    p.rayFamily = kFamilies[i];
    showStatus(model_->editParameters(p));
  });
  connect(level_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
    if (refreshing_) return;
    LAOParameters p = model_->parameters();
    p.subdivision = v;
    showStatus(model_->editParameters(p));
  });
  connect(direction_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    if (i >= kDirectionCount) return; // the "custom" entry shows a direction set elsewhere
    LAOParameters p = model_->parameters();
    p.weightDirection = kDirections[i].v;
    showStatus(model_->editParameters(p));
  });
  connect(clipMode_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    LAOParameters p = model_->parameters();
    p.clipMode = kClipModes[i];
    showStatus(model_->editParameters(p));
  });
}

void LAOPanel::connectLODAndEngine() {
  connect(lodMode_, qOverload<int>(&QComboBox::activated), this, [this](int i) {
    LODOptions lod = model_->lod();
    lod.mode = i == 1 ? LODMode::Auto : LODMode::Full;
    // The CLI's default budget when auto LOD is switched on without one.
    if (lod.mode == LODMode::Auto && lod.settings.budgetBytes == 0) lod.settings.budgetBytes = 256u << 20;
    showStatus(model_->editLOD(lod));
  });
  connect(budget_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int mb) {
    if (refreshing_) return;
    LODOptions lod = model_->lod();
    lod.settings.budgetBytes = static_cast<std::size_t>(mb) << 20;
    showStatus(model_->editLOD(lod));
  });
  connect(engine_, qOverload<int>(&QComboBox::activated), this,
          [this](int i) { showStatus(model_->editEngine(kEngines[i])); });
}

void LAOPanel::refreshLAOControls() {
  const LAOParameters& p = model_->parameters();
  radius_->setValue(p.radius);
  offset_->setMaximum(std::max(0.0, 0.999 * p.radius));
  offset_->setValue(p.offset);
  for (int i = 0; i < 6; ++i)
    if (kFamilies[i] == p.rayFamily) family_->setCurrentIndex(i);
  level_->setValue(p.subdivision);
  const auto count = rayDirections(p.rayFamily, p.subdivision).size();
  rayCount_->setText(count == 1 ? tr("1 ray") : tr("%1 rays").arg(count));
  bias_->setValue(p.weightBias);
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
  clipMode_->setCurrentIndex(p.clipMode == ClipMode::Context ? 1 : 0);
}

void LAOPanel::refreshLODAndEngine() {
  const LODOptions& lod = model_->lod();
  lodMode_->setCurrentIndex(lod.mode == LODMode::Auto ? 1 : 0);
  budget_->setValue(static_cast<int>(lod.settings.budgetBytes >> 20));
  budget_->setEnabled(lod.mode == LODMode::Auto);
  for (int i = 0; i < 3; ++i)
    if (kEngines[i] == model_->engine()) engine_->setCurrentIndex(i);
}

void LAOPanel::setLODInfo(const QString& text) {
  lodInfo_->setText(text);
}
void LAOPanel::setEngineInfo(const QString& text) {
  engineInfo_->setText(text);
}

} // namespace lao::widgets
