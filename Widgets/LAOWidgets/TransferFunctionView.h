#pragma once
// The VTK part of TransferFunctionEditor: one QVTKOpenGLNativeWidget whose vtkContextView scene holds the
// value chart (opacity or emission strength over HU, the HU histogram behind it) and, when the editor has a
// colour function, a colour-bar chart under it, as 3D Slicer's volume-property editor combines them
// (ctkVTKVolumePropertyWidget): vtkCompositeTransferFunctionItem + vtkCompositeControlPointsItem (opacity
// points, colour fill) above, vtkColorTransferFunctionItem + vtkColorTransferControlPointsItem below.
// Both charts use vtkChart::AXES_TO_RECT with the same left and right margins, so a HU value sits at the
// same pixel column in both; only the bottom axis carries HU labels.
#include <QVTKOpenGLNativeWidget.h>

#include <QPointF>

#include <functional>
#include <memory>
#include <vector>

class vtkChartXY;
class vtkColorTransferFunction;
class vtkControlPointsItem;
class vtkObject;
class vtkPiecewiseFunction;

namespace lao::widgets {

class TransferFunctionView : public QVTKOpenGLNativeWidget {
public:
  // withColor: the value curve is filled with the colour function and a colour-bar chart with the colour
  // points sits under it; without, the curve is filled with a plain colour.
  TransferFunctionView(bool withColor, QWidget* parent = nullptr);
  ~TransferFunctionView() override;

  vtkPiecewiseFunction* scalarFunction() const;
  vtkColorTransferFunction* colorFunction() const; // also present without a colour chart (unused there)
  vtkChartXY* valueChart() const;
  vtkChartXY* colorChart() const;          // null without colour
  vtkControlPointsItem* valueItem() const; // control points of the scalar function
  vtkControlPointsItem* colorItem() const; // null without colour
  bool hasColor() const;

  void setRange(double lo, double hi); // x axis of both charts; the items' valid bounds
  double rangeLo() const;
  double rangeHi() const;
  // Bars over [lo, hi], heights log(1 + count) / log(1 + max count) in [0, 1]; empty counts hide it.
  void setHistogram(const std::vector<double>& counts, double lo, double hi);
  int histogramBins() const;
  void requestRender(); // coalesced render on the next event-loop turn

  // Widget (logical pixel) position of a point of `item` (valueItem or colorItem), and the reverse for the
  // value chart: where a click lands. For tests that press and drag with QTest, and for hit tests.
  QPointF widgetPosition(vtkControlPointsItem* item, int index) const;
  QPointF widgetPositionOf(vtkControlPointsItem* item, double x, double y) const;
  // The control point under a widget position (-1: none) and the item it belongs to.
  int pointAt(const QPointF& pos, vtkControlPointsItem** item) const;

  // Hooks for the editor, called after VTK has seen the event (release) or instead of VTK (right press,
  // Delete key: a true return consumes the event).
  std::function<void()> onPress, onRelease;
  std::function<bool(const QPointF&)> onRightPress;
  std::function<bool()> onDeleteKey;

protected:
  bool event(QEvent* e) override;
  void resizeEvent(QResizeEvent* e) override;

private:
  void layoutCharts();
  void updateVisibility(); // an empty function's item would draw an uninitialised texture
  void onFunctionModified(vtkObject*, unsigned long, void*) { updateVisibility(); }
  struct Impl;
  std::unique_ptr<Impl> d_;
};

} // namespace lao::widgets
