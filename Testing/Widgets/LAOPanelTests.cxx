// ParametersModel and LAOPanel: one validated signal per user edit, none for the owner's setters, the gain
// box, "Same as main", the ray count, LOD and engine, and a panel that builds and closes without warnings.
#include "WidgetsTesting.h"

#include "LAOIO/Presets.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/ParametersModel.h"
#include "LAOWidgets/TransferFunctionEditor.h"
#include "LAOWidgets/TransferFunctionView.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QPushButton>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>
#include <vtkOutputWindow.h>
#include <vtkSetGet.h>

#include <cmath>
#include <memory>

using lao::widgets::LAOPanel;
using lao::widgets::ParametersModel;
using lao::widgets::TransferFunctionEditor;
using lao::widgets::testing::processEvents;
using lao::widgets::testing::WidgetTest;

namespace {
lao::LAOParameters emissive() {
  lao::LAOParameters p;
  p.emission.enabled = true;
  p.emission.color = {{{150, {1.0, 0.25, 0.1}}, {450, {1.0, 0.45, 0.2}}}};
  p.emission.strength = {{{150, 0.0}, {250, 0.6}, {450, 0.6}, {650, 0.0}}};
  p.absorption.enabled = true;
  p.absorption.opacity = {{{-1000, 0.0}, {300, 0.9}}};
  return p;
}

lao::VolumeProperty mainTF() {
  lao::VolumeProperty vp;
  vp.color = {{{-1000, {0, 0, 0}}, {300, {0.9, 0.8, 0.6}}, {1500, {1, 1, 1}}}};
  vp.scalarOpacity = {{{-1000, 0.0}, {150, 0.0}, {400, 0.5}, {1500, 0.8}}};
  return vp;
}

// Counts every model signal.
struct Spies {
  QSignalSpy vp, lao, lod, engine, rejected;
  explicit Spies(ParametersModel* m)
      : vp(m, &ParametersModel::volumePropertyChanged), lao(m, &ParametersModel::parametersChanged),
        lod(m, &ParametersModel::lodChanged), engine(m, &ParametersModel::engineChanged),
        rejected(m, &ParametersModel::editRejected) {}
  int total() const { return vp.count() + lao.count() + lod.count() + engine.count(); }
};

struct ShownPanel {
  ParametersModel model;
  std::unique_ptr<LAOPanel> panel;
  ShownPanel() {
    model.setVolumeProperty(mainTF());
    model.setParameters(emissive());
    panel = std::make_unique<LAOPanel>(&model);
    panel->setRange(-1024, 2000);
    panel->resize(460, 1000);
    panel->show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(panel.get()));
    processEvents(30);
  }
};

void typeInto(QAbstractSpinBox* box, const QString& text) {
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}
} // namespace

class PanelTest : public WidgetTest {};

TEST_F(PanelTest, TheWarningCountersCountVTKAndQtWarnings) {
  const int vtk0 = lao::widgets::testing::vtkErrors(), qt0 = lao::widgets::testing::qtWarnings();
  vtkGenericWarningMacro("expected: the counters' own test");
  qWarning("expected: the counters' own test");
  EXPECT_EQ(lao::widgets::testing::vtkErrors(), vtk0 + 1);
  EXPECT_EQ(lao::widgets::testing::qtWarnings(), qt0 + 1);
  forgiveMessages();
}

// The model needs no display.
TEST(ParametersModelTest, OwnerSettersEmitNothingAndEditsEmitOnce) {
  ParametersModel model;
  Spies spies(&model);
  model.setVolumeProperty(mainTF());
  model.setParameters(emissive());
  model.setLOD({});
  model.setEngine(lao::Engine::CPU);
  EXPECT_EQ(spies.total(), 0);
  lao::LAOParameters p = model.parameters();
  p.radius = 12.0;
  EXPECT_TRUE(model.editParameters(p));
  EXPECT_TRUE(model.editParameters(p)) << "same value: accepted, no second signal";
  EXPECT_EQ(spies.lao.count(), 1);
  EXPECT_EQ(spies.total(), 1);
}

TEST(ParametersModelTest, RefusesInvalidValuesBeforeEmitting) {
  ParametersModel model;
  model.setParameters(emissive());
  Spies spies(&model);
  lao::LAOParameters p = model.parameters();
  p.offset = 20.0; // beyond the radius (10 mm)
  EXPECT_FALSE(model.editParameters(p));
  EXPECT_EQ(spies.lao.count(), 0);
  EXPECT_EQ(spies.rejected.count(), 1);
  EXPECT_EQ(model.parameters(), emissive()) << "nothing stored";
  EXPECT_NE(model.lastError().indexOf("offset"), -1) << model.lastError().toStdString();

  lao::LODOptions lod;
  lod.light.contrast = 0.5; // light LOD needs auto LOD
  EXPECT_FALSE(model.editLOD(lod));
  EXPECT_EQ(spies.lod.count(), 0);
}

TEST_F(PanelTest, GainBoxMultipliesTheEmittedEmission) {
  ShownPanel s;
  double emittedGain = -1.0, emittedCE = -1.0;
  QObject::connect(&s.model, &ParametersModel::parametersChanged, [&] {
    const lao::EmissionTF& e = s.model.parameters().emission;
    emittedGain = e.gain;
    emittedCE = e.gain * e.strength.evaluate(300.0) * e.color.evaluate(300.0).x;
  });
  Spies spies(&s.model);
  typeInto(s.panel->emissionGain(), "2.5");
  processEvents();
  EXPECT_EQ(spies.lao.count(), 1);
  EXPECT_EQ(spies.total(), 1);
  EXPECT_DOUBLE_EQ(emittedGain, 2.5);
  EXPECT_DOUBLE_EQ(emittedCE, 2.5 * 0.6 * 1.0);
  lao::LAOParameters expected = emissive();
  expected.emission.gain = 2.5;
  EXPECT_EQ(s.model.parameters(), expected) << "only the gain changed";
}

TEST_F(PanelTest, SameAsMainCopiesTheMainOpacity) {
  ShownPanel s;
  Spies spies(&s.model);
  QTest::mouseClick(s.panel->sameAsMainButton(), Qt::LeftButton);
  processEvents();
  EXPECT_EQ(spies.lao.count(), 1);
  EXPECT_EQ(spies.vp.count(), 0);
  EXPECT_EQ(s.model.parameters().absorption.opacity, mainTF().scalarOpacity);
  EXPECT_EQ(s.panel->absorptionEditor()->scalarFunction(), mainTF().scalarOpacity) << "the editor shows it";
  EXPECT_TRUE(s.model.parameters().absorption.enabled);
}

TEST_F(PanelTest, MainEditorEditBecomesOneVolumePropertyChange) {
  ShownPanel s;
  Spies spies(&s.model);
  TransferFunctionEditor* main = s.panel->mainEditor();
  main->selectPoint(TransferFunctionEditor::Target::Scalar, 2);
  typeInto(main->valueBox(), "0.35");
  processEvents();
  EXPECT_EQ(spies.vp.count(), 1);
  EXPECT_EQ(spies.total(), 1);
  EXPECT_DOUBLE_EQ(s.model.volumeProperty().scalarOpacity.points[2].y, 0.35);
  EXPECT_EQ(s.model.volumeProperty().color, mainTF().color);
}

TEST_F(PanelTest, EnablingEmissionWithoutPointsIsRefused) {
  ShownPanel s;
  lao::LAOParameters p; // emission off, no emission points
  s.model.setParameters(p);
  s.panel->refresh();
  Spies spies(&s.model);
  QTest::mouseClick(s.panel->emissionEnabled(), Qt::LeftButton);
  processEvents();
  EXPECT_EQ(spies.lao.count(), 0);
  EXPECT_EQ(spies.rejected.count(), 1);
  EXPECT_FALSE(s.panel->emissionEnabled()->isChecked()) << "the box shows the model's value again";
  EXPECT_NE(s.panel->status().indexOf("emission"), -1) << s.panel->status().toStdString();
  EXPECT_FALSE(s.model.parameters().emission.enabled);
}

TEST_F(PanelTest, AnEditorKeepsAtLeastTwoPointsAsVTKsItemsDo) {
  ShownPanel s;
  Spies spies(&s.model);
  TransferFunctionEditor* e = s.panel->emissionEditor();
  e->selectPoint(TransferFunctionEditor::Target::Color, 0);
  EXPECT_FALSE(e->removeCurrentPoint()) << "vtkControlPointsItem refuses to go below two points";
  processEvents();
  EXPECT_EQ(spies.total(), 0);
  EXPECT_EQ(e->colorFunction(), emissive().emission.color);
}

TEST_F(PanelTest, RaySetShowsItsRayCount) {
  ShownPanel s;
  Spies spies(&s.model);
  EXPECT_EQ(s.panel->rayCountLabel()->text(), "20 rays") << "icosahedron faces, level 0";
  const int icosa = s.panel->rayFamilyBox()->findText("icosahedron-vertices");
  ASSERT_GE(icosa, 0);
  s.panel->rayFamilyBox()->setCurrentIndex(icosa);
  emit s.panel->rayFamilyBox()->activated(icosa); // as a user's choice
  typeInto(s.panel->rayLevelBox(), "2");
  processEvents();
  EXPECT_EQ(spies.lao.count(), 2);
  EXPECT_EQ(s.model.parameters().rayFamily, lao::RayFamily::IcosahedronVertices);
  EXPECT_EQ(s.model.parameters().subdivision, 2);
  EXPECT_EQ(s.panel->rayCountLabel()->text(), "162 rays");
}

TEST_F(PanelTest, DirectionalWeightingAndClipModeEdits) {
  ShownPanel s;
  Spies spies(&s.model);
  typeInto(s.panel->weightBiasBox(), "0.5");
  const int anterior = s.panel->weightDirectionBox()->findText("from anterior");
  ASSERT_GE(anterior, 0);
  s.panel->weightDirectionBox()->setCurrentIndex(anterior);
  emit s.panel->weightDirectionBox()->activated(anterior);
  s.panel->clipModeBox()->setCurrentIndex(1);
  emit s.panel->clipModeBox()->activated(1);
  processEvents();
  EXPECT_EQ(spies.lao.count(), 3);
  EXPECT_DOUBLE_EQ(s.model.parameters().weightBias, 0.5);
  EXPECT_EQ(s.model.parameters().weightDirection, glm::dvec3(0, -1, 0)) << "anterior is -y in LPS";
  EXPECT_EQ(s.model.parameters().clipMode, lao::ClipMode::Context);
}

TEST_F(PanelTest, LODAndEngineEditsAndOwnerInfo) {
  ShownPanel s;
  Spies spies(&s.model);
  EXPECT_FALSE(s.panel->budgetBox()->isEnabled()) << "full LOD has no budget";
  s.panel->lodModeBox()->setCurrentIndex(1);
  emit s.panel->lodModeBox()->activated(1);
  processEvents();
  EXPECT_EQ(spies.lod.count(), 1);
  EXPECT_EQ(s.model.lod().mode, lao::LODMode::Auto);
  EXPECT_EQ(s.model.lod().settings.budgetBytes, std::size_t(256) << 20);
  EXPECT_TRUE(s.panel->budgetBox()->isEnabled());
  typeInto(s.panel->budgetBox(), "512");
  processEvents();
  EXPECT_EQ(spies.lod.count(), 2);
  EXPECT_EQ(s.model.lod().settings.budgetBytes, std::size_t(512) << 20);
  s.panel->engineBox()->setCurrentIndex(1);
  emit s.panel->engineBox()->activated(1);
  EXPECT_EQ(spies.engine.count(), 1);
  EXPECT_EQ(s.model.engine(), lao::Engine::CPU);
  s.panel->setLODInfo("data 5.2x smaller");
  s.panel->setEngineInfo("CPU: llvmpipe is a software rasterizer");
  EXPECT_EQ(s.panel->lodInfoLabel()->text(), "data 5.2x smaller");
  EXPECT_EQ(spies.total(), 3) << "the owner's info labels emit nothing";
}

TEST_F(PanelTest, RefreshAfterOwnerSettersEmitsNothing) {
  ShownPanel s;
  Spies spies(&s.model);
  lao::LAOParameters p = emissive();
  p.radius = 25.0;
  p.emission.gain = 3.0;
  s.model.setParameters(p);
  lao::VolumeProperty vp = mainTF();
  vp.scalarOpacity.points[1].y = 0.1;
  s.model.setVolumeProperty(vp);
  s.panel->refresh();
  processEvents(20);
  EXPECT_EQ(spies.total(), 0);
  EXPECT_EQ(s.panel->radiusBox()->value(), 25.0);
  EXPECT_EQ(s.panel->emissionGain()->value(), 3.0);
  EXPECT_EQ(s.panel->mainEditor()->scalarFunction(), vp.scalarOpacity);
}

TEST_F(PanelTest, BuildsShowsAndClosesWithoutVTKOrQtWarnings) {
  // WidgetTest::TearDown checks the counters; this test only exercises the whole life of a panel.
  const lao::Preset bone = lao::findPreset("ct-bone");
  ParametersModel model;
  model.setVolumeProperty(bone.volumeProperty);
  model.setParameters(bone.lao);
  auto panel = std::make_unique<LAOPanel>(&model);
  std::vector<double> counts(256);
  for (std::size_t i = 0; i < counts.size(); ++i) counts[i] = 1000.0 * std::exp(-0.001 * double(i * i)) + 3.0;
  panel->setRange(-1024, 3071);
  panel->setHistogram(counts, -1024, 3071);
  panel->show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(panel.get()));
  processEvents(100);
  const QImage image = panel->grab().toImage();
  EXPECT_FALSE(image.isNull());
  panel->close();
  panel.reset();
  processEvents(20);
}
