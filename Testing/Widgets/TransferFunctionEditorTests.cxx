// TransferFunctionEditor: lao <-> VTK round trips, one changed() per committed edit (numeric row, VTK item
// API, real mouse drags through QTest), clamping.
#define QTEST_QPA_MOUSE_HANDLING // QTest mouse events through the window system: moves carry the buttons
#include "WidgetsTesting.h"

#include "LAOIO/Presets.h"
#include "LAOWidgets/TransferFunctionEditor.h"
#include "LAOWidgets/TransferFunctionView.h"

#include <vtkColorTransferFunction.h>
#include <vtkContextMouseEvent.h>
#include <vtkControlPointsItem.h>
#include <vtkPiecewiseFunction.h>

#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QTest>

#include <filesystem>

using lao::widgets::TransferFunctionEditor;
using lao::widgets::testing::processEvents;
using lao::widgets::testing::WidgetTest;
using Mode = TransferFunctionEditor::Mode;
using Target = TransferFunctionEditor::Target;

namespace {
lao::ScalarFunction ramp() {
  return {{{-500, 0.0}, {100, 0.25}, {400, 0.5}, {800, 1.0}}};
}
lao::ColorFunction warm() {
  return {{{-500, {0.2, 0.1, 0.1}}, {200, {0.9, 0.5, 0.3}}, {900, {1.0, 1.0, 0.9}}}};
}

// An editor shown on screen (the charts need a GL context for their transforms and for mouse events).
struct ShownEditor {
  TransferFunctionEditor editor;
  explicit ShownEditor(Mode mode) : editor(mode) {
    editor.resize(460, 220);
    editor.setRange(-1000, 2000);
    editor.setFunctions(warm(), ramp());
    editor.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&editor));
    processEvents(50);
  }
  QWidget* chart() { return editor.view(); }
};

void typeInto(QDoubleSpinBox* box, const QString& text) {
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, text);
  QTest::keyClick(box, Qt::Key_Return);
}
} // namespace

class EditorTest : public WidgetTest {};

TEST_F(EditorTest, RoundTripsEverySlicerPresetExactly) {
  const std::string xml = std::string(LAO_SHARED_DATA) + "/slicer/presets.xml";
  if (!std::filesystem::exists(xml)) GTEST_SKIP() << xml << " not found (../shared/data)";
  std::vector<std::string> skipped;
  const auto presets = lao::readSlicerPresetsXml(xml, &skipped);
  ASSERT_FALSE(presets.empty());
  TransferFunctionEditor editor(Mode::ColorOpacity);
  QSignalSpy spy(&editor, &TransferFunctionEditor::changed);
  for (const lao::Preset& p : presets) {
    editor.setFunctions(p.volumeProperty.color, p.volumeProperty.scalarOpacity);
    EXPECT_EQ(editor.colorFunction(), p.volumeProperty.color) << p.name;
    EXPECT_EQ(editor.scalarFunction(), p.volumeProperty.scalarOpacity) << p.name;
  }
  processEvents();
  EXPECT_EQ(spy.count(), 0) << "the owner's setFunctions emits nothing";
}

TEST_F(EditorTest, NumericValueEditEmitsOneChangeWithTheNewValue) {
  ShownEditor s(Mode::ColorOpacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  s.editor.selectPoint(Target::Scalar, 2);
  ASSERT_TRUE(s.editor.valueBox()->isEnabled());
  typeInto(s.editor.valueBox(), "0.7");
  processEvents();
  EXPECT_EQ(spy.count(), 1);
  const lao::ScalarFunction f = s.editor.scalarFunction();
  ASSERT_EQ(f.points.size(), 4u);
  EXPECT_DOUBLE_EQ(f.points[2].y, 0.7);
  EXPECT_EQ(f.points[2].x, 400.0) << "x untouched";
  EXPECT_EQ(s.editor.colorFunction(), warm()) << "colour untouched";
}

TEST_F(EditorTest, NumericXEditClampsToTheHURangeAndNeighbours) {
  ShownEditor s(Mode::ColorOpacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  s.editor.selectPoint(Target::Scalar, 3);
  typeInto(s.editor.xBox(), "5000");
  processEvents();
  EXPECT_EQ(s.editor.scalarFunction().points[3].x, 2000.0) << "clamped to the range's upper end";
  EXPECT_EQ(s.editor.xBox()->value(), 2000.0) << "the box shows the clamped value";
  s.editor.selectPoint(Target::Scalar, 0);
  typeInto(s.editor.xBox(), "-3000");
  processEvents();
  EXPECT_EQ(s.editor.scalarFunction().points[0].x, -1000.0) << "clamped to the range's lower end";
  s.editor.selectPoint(Target::Scalar, 1);
  typeInto(s.editor.xBox(), "650");
  processEvents();
  EXPECT_EQ(s.editor.scalarFunction().points[1].x, 400.0) << "not past the next point";
  EXPECT_EQ(spy.count(), 3);
}

TEST_F(EditorTest, ColorBoxesEditTheSelectedColourPoint) {
  ShownEditor s(Mode::ColorOpacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  s.editor.selectPoint(Target::Color, 1);
  EXPECT_FALSE(s.editor.valueBox()->isEnabled());
  typeInto(s.editor.colorBox(1), "0.25");
  processEvents();
  EXPECT_EQ(spy.count(), 1);
  const lao::ColorFunction c = s.editor.colorFunction();
  EXPECT_EQ(c.points[1].rgb, glm::dvec3(0.9, 0.25, 0.3));
  EXPECT_EQ(s.editor.scalarFunction(), ramp());
}

TEST_F(EditorTest, VTKItemDragEmitsOneChangeAfterTheInteraction) {
  ShownEditor s(Mode::Opacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  vtkControlPointsItem* item = s.editor.scalarItem();
  // A drag as VTK's item performs it: StartInteraction ... EndInteraction, one SetControlPoint per move.
  for (int step = 1; step <= 10; ++step) {
    double p[4];
    item->GetControlPoint(1, p);
    p[0] = 100 + 20 * step;
    p[1] = 0.25 + 0.05 * step;
    item->SetControlPoint(1, p);
  }
  EXPECT_EQ(spy.count(), 0) << "nothing before the event loop runs";
  processEvents();
  EXPECT_EQ(spy.count(), 1);
  EXPECT_EQ(s.editor.scalarFunction().points[1].x, 300.0);
  EXPECT_DOUBLE_EQ(s.editor.scalarFunction().points[1].y, 0.75);
}

TEST_F(EditorTest, MouseDragWithQTestEmitsOneChangeAtRelease) {
  ShownEditor s(Mode::ColorOpacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  auto* view = s.editor.view();
  vtkControlPointsItem* item = s.editor.scalarItem();
  const QPoint start = view->widgetPosition(item, 1).toPoint(); // (100 HU, 0.25)
  const QPoint end = view->widgetPositionOf(item, 250.0, 0.6).toPoint();
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  for (int i = 1; i <= 8; ++i) {
    QTest::mouseMove(view, start + (end - start) * i / 8);
    processEvents(5);
  }
  EXPECT_EQ(spy.count(), 0) << "no change while the button is held";
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, end);
  processEvents(20);
  EXPECT_EQ(spy.count(), 1);
  const lao::ScalarFunction f = s.editor.scalarFunction();
  ASSERT_EQ(f.points.size(), 4u) << "moved, not added";
  const double huPerPixel = 3000.0 / (view->width() - 54);
  EXPECT_NEAR(f.points[1].x, 250.0, 2 * huPerPixel);
  EXPECT_NEAR(f.points[1].y, 0.6, 0.03);
  EXPECT_EQ(s.editor.currentTarget(), Target::Scalar);
  EXPECT_EQ(s.editor.currentPoint(), 1);
  EXPECT_NEAR(s.editor.xBox()->value(), f.points[1].x, 0.05) << "the numeric row shows the dragged point";
}

TEST_F(EditorTest, ClickOnEmptySpotAddsOnePoint) {
  ShownEditor s(Mode::Opacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  auto* view = s.editor.view();
  const QPoint at = view->widgetPositionOf(s.editor.scalarItem(), 1500.0, 0.3).toPoint();
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, at);
  processEvents(20);
  EXPECT_EQ(spy.count(), 1);
  const lao::ScalarFunction f = s.editor.scalarFunction();
  ASSERT_EQ(f.points.size(), 5u);
  EXPECT_NEAR(f.points[4].x, 1500.0, 10.0);
  EXPECT_NEAR(f.points[4].y, 0.3, 0.03);
}

TEST_F(EditorTest, RightClickAndDeleteKeyRemoveOnePointEach) {
  ShownEditor s(Mode::ColorOpacity);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  auto* view = s.editor.view();
  QTest::mouseClick(view, Qt::RightButton, Qt::NoModifier,
                    view->widgetPosition(s.editor.scalarItem(), 2).toPoint());
  processEvents(20);
  EXPECT_EQ(spy.count(), 1);
  EXPECT_EQ(s.editor.scalarFunction().points.size(), 3u);
  EXPECT_EQ(s.editor.colorFunction(), warm());

  s.editor.selectPoint(Target::Color, 1);
  view->setFocus();
  QTest::keyClick(view, Qt::Key_Delete);
  processEvents(20);
  EXPECT_EQ(spy.count(), 2);
  ASSERT_EQ(s.editor.colorFunction().points.size(), 2u);
  EXPECT_EQ(s.editor.colorFunction().points[1].x, 900.0);
  EXPECT_EQ(s.editor.currentTarget(), Target::None);
}

TEST_F(EditorTest, OwnerSettersEmitNothing) {
  ShownEditor s(Mode::ColorStrength);
  QSignalSpy spy(&s.editor, &TransferFunctionEditor::changed);
  s.editor.setFunctions(warm(), {{{0, 0.0}, {300, 1.0}}});
  s.editor.setRange(-200, 1200);
  s.editor.setHistogram({1, 10, 100, 1000, 100, 10}, -200, 1200);
  s.editor.setScalarFunction(ramp());
  processEvents(20);
  EXPECT_EQ(spy.count(), 0);
  EXPECT_EQ(s.editor.scalarFunction(), ramp());
  EXPECT_EQ(s.editor.view()->histogramBins(), 6);
}

TEST_F(EditorTest, AnEmptyColourFunctionDrawsNoColourBar) {
  // VTK 9.1's colour items draw an uninitialised texture for an empty function; the view hides them.
  TransferFunctionEditor editor(Mode::ColorStrength);
  editor.resize(460, 220);
  editor.setRange(-1000, 2000);
  editor.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&editor));
  processEvents(100);
  const QImage image = editor.view()->grab().toImage();
  const int y = static_cast<int>(editor.view()->widgetPositionOf(editor.colorItem(), 0.0, 0.5).y());
  int coloured = 0;
  for (int x = 60; x < image.width() - 20; ++x) {
    const QColor c = image.pixelColor(x, y);
    if (c.red() < 230 || c.green() < 230 || c.blue() < 230) ++coloured;
  }
  EXPECT_EQ(coloured, 0) << "pixels on the colour bar row that are not background";
}
