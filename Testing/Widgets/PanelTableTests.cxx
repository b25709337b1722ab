// The panel's controls come from the field table: every row with a single value has a control named by
// its key whose range, special value and step are the row's; the ends of the range are taken as one edit,
// the model refuses just outside them with one line naming the setting and its range; and a row added to
// the table appears in a new panel with no other change.
#include "WidgetsTesting.h"

#include "../Cxx/TableTesting.h"
#include "LAOCore/ParameterTable.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/ParametersModel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSpinBox>

#include <cmath>
#include <memory>
#include <string>

using lao::widgets::LAOPanel;
using lao::widgets::ParametersModel;
using lao::widgets::testing::processEvents;
using lao::widgets::testing::WidgetTest;

namespace {
using PanelTableTest = WidgetTest;

bool hasControl(const lao::ParameterField& f) {
  return f.offeredBy(lao::kViewer) &&
         (f.widget.kind == lao::WidgetKind::Spin || f.widget.kind == lao::WidgetKind::Combo ||
          f.widget.kind == lao::WidgetKind::Check);
}

// Settings in which every row can move alone (light LOD needs auto multiresolution, the radius an offset
// below it).
lao::Settings movable() {
  lao::Settings s;
  s.lodMode = lao::LODMode::Auto;
  s.lao.offset = 0.0;
  s.lao.emission.color.points = {{100, {1, 0.5, 0}}};
  s.lao.emission.strength.points = {{100, 0}, {400, 1}};
  s.lao.absorption.opacity.points = {{-200, 0}, {300, 0.2}};
  return s;
}
} // namespace

TEST_F(PanelTableTest, EveryRowHasAControlWithTheTablesRange) {
  ParametersModel model;
  model.setSettings(movable());
  LAOPanel panel(&model);
  int checked = 0;
  for (const lao::ParameterField& f : lao::parameterFields()) {
    if (!hasControl(f)) continue;
    QWidget* w = panel.fieldControl(f.key);
    ASSERT_NE(w, nullptr) << f.key;
    EXPECT_EQ(w->objectName().toStdString(), f.key);
    EXPECT_NE(w->toolTip().indexOf(QString::fromUtf8(f.help).left(20)), -1) << f.key;
    const lao::Range r = lao::fieldRange(f, model.settings());
    if (auto* d = qobject_cast<QDoubleSpinBox*>(w)) {
      EXPECT_EQ(d->decimals(), f.widget.decimals) << f.key;
      EXPECT_EQ(d->singleStep(), f.widget.step) << f.key;
      if (std::isfinite(r.hi)) {
        EXPECT_DOUBLE_EQ(d->maximum(), r.hi) << f.key;
      }
      if (!f.special.name && !r.loOpen) {
        EXPECT_DOUBLE_EQ(d->minimum(), r.lo) << f.key;
      }
      if (f.special.name) {
        EXPECT_EQ(d->specialValueText().toStdString(), f.special.name) << f.key;
      }
    } else if (auto* i = qobject_cast<QSpinBox*>(w)) {
      EXPECT_EQ(i->maximum(), static_cast<int>(r.hi)) << f.key;
      EXPECT_EQ(i->minimum(), static_cast<int>(f.special.name ? std::min(r.lo, f.special.value) : r.lo));
    } else if (auto* c = qobject_cast<QComboBox*>(w)) {
      EXPECT_EQ(c->count(), std::get<lao::EnumRef>(f.slot).count) << f.key;
    } else {
      EXPECT_NE(qobject_cast<QCheckBox*>(w), nullptr) << f.key;
    }
    ++checked;
  }
  EXPECT_GE(checked, 20);
  EXPECT_EQ(panel.fieldControl("projection"), nullptr)
      << "the CLI's: the viewer's 3D view has its own camera";
  LAOPanel slicer(&model, nullptr, {}, lao::kSlicer);
  EXPECT_EQ(slicer.fieldControl("renderStepFactor"), nullptr) << "Slicer's quality sets the sample distance";
  EXPECT_NE(slicer.fieldControl("exposure"), nullptr);
}

// Through the model, as the panel's controls edit it: the ends are taken (one signal), just outside is
// refused naming the setting and the range.
TEST(ParametersModelTableTest, RangeEndsTakenJustOutsideRefused) {
  for (const lao::ParameterField& f : lao::parameterFields()) {
    if (f.kind() != lao::FieldKind::Double && f.kind() != lao::FieldKind::Int) continue;
    ParametersModel model;
    model.setSettings(movable());
    const lao::Settings base = model.settings();
    const lao::Range r = lao::fieldRange(f, base);
    auto edit = [&](double v) {
      lao::Settings s = base;
      lao::setNumericValue(f, s, v);
      return model.editSettings(s);
    };
    if (std::isfinite(r.lo) && !r.loOpen) {
      EXPECT_TRUE(edit(r.lo)) << f.key << " " << r.lo;
    }
    if (std::isfinite(r.hi) && !r.hiOpen) {
      EXPECT_TRUE(edit(r.hi)) << f.key << " " << r.hi;
    }
    model.setSettings(base);
    QSignalSpy rejected(&model, &ParametersModel::editRejected);
    for (bool upper : {false, true}) {
      const auto outside = lao::test::justOutside(f, base, upper);
      if (!outside) continue;
      const double v = *outside;
      EXPECT_FALSE(edit(v)) << f.key << " " << v;
      EXPECT_NE(model.lastError().indexOf(f.key), -1) << model.lastError().toStdString();
      EXPECT_NE(model.lastError().indexOf(QString::fromStdString(r.text())), -1)
          << model.lastError().toStdString();
      EXPECT_TRUE(model.settings() == base) << f.key;
    }
    EXPECT_GE(rejected.count(), 1) << f.key;
  }
}

// Each part of the table has its own signal: a LAO row is parametersChanged, a rendering row
// settingsChanged, and so on; one per edit.
TEST(ParametersModelTableTest, EachRowEmitsItsPartsSignalOnce) {
  for (const lao::ParameterField& f : lao::parameterFields()) {
    if (f.kind() == lao::FieldKind::Vec3 || f.kind() == lao::FieldKind::ClipPlanes ||
        f.kind() == lao::FieldKind::ScalarTF || f.kind() == lao::FieldKind::ColorTF)
      continue;
    ParametersModel model;
    model.setSettings(movable());
    QSignalSpy lao(&model, &ParametersModel::parametersChanged), lod(&model, &ParametersModel::lodChanged),
        engine(&model, &ParametersModel::engineChanged), other(&model, &ParametersModel::settingsChanged);
    const lao::Settings s = lao::test::withOtherValue(f, model.settings());
    ASSERT_TRUE(model.editSettings(s)) << f.key << ": " << model.lastError().toStdString();
    EXPECT_EQ(lao.count(), f.isLAO() ? 1 : 0) << f.key;
    EXPECT_EQ(lod.count(), f.group == lao::FieldGroup::LOD ? 1 : 0) << f.key;
    EXPECT_EQ(engine.count(), f.group == lao::FieldGroup::Engine ? 1 : 0) << f.key;
    EXPECT_EQ(other.count(), f.group == lao::FieldGroup::Render || f.group == lao::FieldGroup::Input ? 1 : 0)
        << f.key;
  }
}

// A setting added to the table (here a test-only row) is a control of a new panel, edits the model and is
// in the node's attributes and the CLI's help (their tests) with no other change.
TEST_F(PanelTableTest, ARowAddedToTheTableAppearsInThePanel) {
  // A row needs a member of lao::Settings: this one shares the exposure's (a real one has its own).
  lao::ParameterField row = lao::parameterField("exposure");
  row.key = "testOnlySetting";
  row.json = "render.testOnly";
  row.cli = "--test-only";
  row.help = "a setting only this test declares";
  row.widget.label = "Test only";
  row.slot = +[](lao::Settings& s) -> double& { return s.exposure; };
  lao::addParameterField(row);
  struct Remove {
    ~Remove() { lao::removeParameterField("testOnlySetting"); }
  } remove; // the other tests of this process see the table as declared
  ParametersModel model;
  LAOPanel panel(&model);
  panel.show();
  processEvents(5);
  auto* box = qobject_cast<QDoubleSpinBox*>(panel.fieldControl("testOnlySetting"));
  ASSERT_NE(box, nullptr);
  EXPECT_DOUBLE_EQ(box->value(), lao::Settings().exposure);
  EXPECT_DOUBLE_EQ(box->maximum(), row.range.hi);
  QSignalSpy other(&model, &ParametersModel::settingsChanged);
  box->setValue(3.25);
  EXPECT_EQ(other.count(), 1);
  EXPECT_DOUBLE_EQ(model.settings().exposure, 3.25);
  EXPECT_NE(lao::Settings().toAttributes().count("testOnlySetting"), 0u);
}
