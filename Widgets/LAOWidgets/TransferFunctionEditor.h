#pragma once
// lao::widgets::TransferFunctionEditor: a transfer function over HU edited on VTK charts (the way 3D
// Slicer's volume-property editor does) with a numeric row for the selected point.
//
//  - ColorOpacity (main TF) and ColorStrength (emission TF): the value curve (opacity / emission strength)
//    filled with the colour function, its points above; a colour bar with the colour points below.
//  - Opacity (absorption TF): the opacity curve and its points only.
//
// x is HU over setRange(lo, hi) (the data's range), y is in [0, 1] for every mode: VTK's control-point
// items clamp y to [0, 1], so emission strengths are edited in [0, 1] and scaled by the emission gain (the
// panel's gain box, up to 1000). Points loaded with y > 1 or x outside the range are kept unchanged until
// they are edited (they are drawn at the chart's edge).
//
// Mouse (VTK's items): left click on an empty spot adds a point, drag moves one (clamped to the HU range and
// between its neighbours), double click on a colour point opens a colour dialog, right click or the Delete
// key removes one (VTK's items keep at least two points per function). The numeric row edits the selected
// point: its HU (clamped to the range and between its neighbours) and its value (opacity, strength) or, for
// a colour point, its colour (three boxes, or the colour button's dialog).
//
// changed() is emitted exactly once per committed user change: at mouse release after a drag or click that
// changed the function, after a removal, after a numeric edit. Mouse moves while dragging emit nothing, and
// the owner's setters (setFunctions, setScalarFunction, setRange, setHistogram) never emit.
#include "LAOCore/TransferFunction.h"

#include <QWidget>

#include <memory>
#include <vector>

class QDoubleSpinBox;
class QToolButton;
class vtkColorTransferFunction;
class vtkControlPointsItem;
class vtkObject;
class vtkPiecewiseFunction;

namespace lao::widgets {

class TransferFunctionView;

class TransferFunctionEditor : public QWidget {
  Q_OBJECT
public:
  enum class Mode { ColorOpacity, ColorStrength, Opacity };
  // Which function the selected point belongs to.
  enum class Target { None, Scalar, Color };

  explicit TransferFunctionEditor(Mode mode, QWidget* parent = nullptr);
  ~TransferFunctionEditor() override;
  Mode mode() const;

  // ---- the owner (no changed()) ----
  // Opacity mode ignores the colour function. Linear nodes round-trip exactly (lao::vtk::toVTK/fromVTK).
  void setFunctions(const ColorFunction& color, const ScalarFunction& scalar);
  void setScalarFunction(const ScalarFunction& scalar);
  ColorFunction colorFunction() const; // empty in Opacity mode
  ScalarFunction scalarFunction() const;
  void setRange(double lo, double hi); // HU range of the data: the x axis and the clamp of edits
  double rangeLo() const;
  double rangeHi() const;
  // Histogram of the volume's HU: counts of equal bins over [lo, hi], drawn log-scaled behind the curve.
  void setHistogram(const std::vector<double>& counts, double lo, double hi);

  // ---- the selected point and the numeric row's edits (as a user; each emits changed() once) ----
  Target currentTarget() const;
  int currentPoint() const; // -1: none
  void selectPoint(Target target, int index);
  bool setCurrentX(double hu);    // clamped to the range and between the point's neighbours
  bool setCurrentValue(double y); // clamped to [0, 1]; scalar points only
  bool setCurrentColor(double r, double g, double b); // clamped to [0, 1]; colour points only
  bool removeCurrentPoint();

  // The parts, for owners that add to the charts and for tests.
  TransferFunctionView* view() const;
  vtkPiecewiseFunction* vtkScalar() const;
  vtkColorTransferFunction* vtkColor() const;
  vtkControlPointsItem* scalarItem() const;
  vtkControlPointsItem* colorItem() const; // null in Opacity mode
  QDoubleSpinBox* xBox() const;
  QDoubleSpinBox* valueBox() const;
  QDoubleSpinBox* colorBox(int component) const; // 0 red, 1 green, 2 blue; null in Opacity mode

signals:
  void changed();
  void currentPointChanged();

private:
  struct Impl;
  std::unique_ptr<Impl> d_;
  void commit();         // emits changed() when the functions differ from the last committed ones
  void scheduleCommit(); // commit on the next event-loop turn (changes outside a mouse drag)
  void updateNumericRow();
  void onVTKCurrentPoint(vtkControlPointsItem* item);
  void onVTKModified(vtkObject*, unsigned long, void*);
  void onVTKEvent(vtkObject* caller, unsigned long event, void*);
  void editColorDialog();
};

} // namespace lao::widgets
