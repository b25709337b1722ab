#include "LAOWidgets/TransferFunctionEditor.h"

#include "LAOVTK/VTKAdapters.h"
#include "LAOWidgets/TransferFunctionView.h"

#include <QVTKInteractor.h>
#include <vtkColorTransferFunction.h>
#include <vtkCommand.h>
#include <vtkContextMouseEvent.h>
#include <vtkControlPointsItem.h>
#include <vtkPiecewiseFunction.h>

#include <QColorDialog>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPixmap>
#include <QSignalBlocker>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>

namespace lao::widgets {

struct TransferFunctionEditor::Impl {
  Mode mode;
  TransferFunctionView* view = nullptr;
  QLabel* pointLabel = nullptr;
  QDoubleSpinBox* x = nullptr;
  QLabel* valueLabel = nullptr;
  QDoubleSpinBox* y = nullptr;
  QLabel* rgbLabel = nullptr;
  QDoubleSpinBox* rgb[3] = {nullptr, nullptr, nullptr};
  QToolButton* colorButton = nullptr;
  QToolButton* removeButton = nullptr;

  Target target = Target::None;
  int index = -1;
  bool updating = false;  // the editor itself changes the VTK objects: no commit, no selection change
  bool mouseDown = false; // left button held on the chart: changes wait for the release
  bool commitPending = false;
  ColorFunction committedColor;
  ScalarFunction committedScalar;
  std::vector<std::pair<vtkObject*, unsigned long>> observers;

  vtkControlPointsItem* item(Target t) const {
    return t == Target::Scalar ? view->valueItem() : (t == Target::Color ? view->colorItem() : nullptr);
  }
  int count(Target t) const {
    return t == Target::Scalar ? view->scalarFunction()->GetSize()
                               : (t == Target::Color ? view->colorFunction()->GetSize() : 0);
  }
  double nodeX(Target t, int i) const {
    double v[6] = {0, 0, 0, 0, 0, 0};
    if (t == Target::Scalar) view->scalarFunction()->GetNodeValue(i, v);
    if (t == Target::Color) view->colorFunction()->GetNodeValue(i, v);
    return v[0];
  }
};

namespace {
QDoubleSpinBox* makeBox(const char* name, double lo, double hi, int decimals, double step, int width) {
  auto* box = new QDoubleSpinBox;
  box->setObjectName(name);
  box->setRange(lo, hi);
  box->setDecimals(decimals);
  box->setSingleStep(step);
  box->setKeyboardTracking(false); // valueChanged at Enter, focus loss or an arrow step: one edit each
  box->setButtonSymbols(QAbstractSpinBox::NoButtons);
  box->setMinimumWidth(width);
  box->setAccelerated(true);
  return box;
}

QIcon swatch(double r, double g, double b) {
  QPixmap pm(14, 14);
  pm.fill(QColor::fromRgbF(std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0), std::clamp(b, 0.0, 1.0)));
  return QIcon(pm);
}
} // namespace

TransferFunctionEditor::TransferFunctionEditor(Mode mode, QWidget* parent)
    : QWidget(parent), d_(std::make_unique<Impl>()) {
  Impl& d = *d_;
  d.mode = mode;
  d.view = new TransferFunctionView(mode != Mode::Opacity, this);
  d.view->setObjectName("chart");

  auto* row = new QHBoxLayout;
  row->setContentsMargins(0, 0, 0, 0);
  row->setSpacing(4);
  d.pointLabel = new QLabel(tr("HU"));
  d.x = makeBox("pointX", -1e6, 1e6, 1, 1.0, 58);
  d.x->setToolTip(tr("HU of the selected point (within the data range and its neighbours)"));
  d.valueLabel = new QLabel(mode == Mode::ColorStrength ? tr("strength") : tr("opacity"));
  d.y = makeBox("pointValue", 0.0, 1.0, 3, 0.01, 46);
  d.y->setToolTip(mode == Mode::ColorStrength ? tr("Emission strength of the selected point (0 to 1)")
                                              : tr("Opacity of the selected point (0 to 1)"));
  row->addWidget(d.pointLabel);
  row->addWidget(d.x);
  row->addWidget(d.valueLabel);
  row->addWidget(d.y);
  if (mode != Mode::Opacity) {
    d.rgbLabel = new QLabel(tr("RGB"));
    row->addWidget(d.rgbLabel);
    const char* names[3] = {"pointRed", "pointGreen", "pointBlue"};
    for (int c = 0; c < 3; ++c) {
      d.rgb[c] = makeBox(names[c], 0.0, 1.0, 2, 0.05, 36);
      d.rgb[c]->setToolTip(tr("Colour of the selected colour point (0 to 1)"));
      row->addWidget(d.rgb[c]);
    }
    d.colorButton = new QToolButton;
    d.colorButton->setObjectName("pointColorButton");
    d.colorButton->setToolTip(tr("Choose the colour of the selected colour point"));
    d.colorButton->setAutoRaise(true);
    row->addWidget(d.colorButton);
  }
  row->addStretch(1);
  d.removeButton = new QToolButton;
  d.removeButton->setObjectName("pointRemove");
  d.removeButton->setText(QString::fromUtf8("\u2715"));
  d.removeButton->setToolTip(tr("Remove the selected point (Delete key, or right click on the point)"));
  d.removeButton->setAutoRaise(true);
  row->addWidget(d.removeButton);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  layout->addWidget(d.view, 1);
  layout->addLayout(row);

  connect(d.x, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    if (!d_->updating) setCurrentX(v);
  });
  connect(d.y, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    if (!d_->updating) setCurrentValue(v);
  });
  for (int c = 0; c < 3 && d.rgb[0]; ++c)
    connect(d.rgb[c], qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] {
      if (!d_->updating) setCurrentColor(d_->rgb[0]->value(), d_->rgb[1]->value(), d_->rgb[2]->value());
    });
  if (d.colorButton) connect(d.colorButton, &QToolButton::clicked, this, [this] { editColorDialog(); });
  connect(d.removeButton, &QToolButton::clicked, this, [this] { removeCurrentPoint(); });

  d.view->onPress = [this] { d_->mouseDown = true; };
  d.view->onRelease = [this] {
    d_->mouseDown = false;
    commit();
    updateNumericRow();
  };
  d.view->onRightPress = [this](const QPointF& pos) {
    vtkControlPointsItem* item = nullptr;
    const int i = d_->view->pointAt(pos, &item);
    if (i < 0) return false;
    selectPoint(item == d_->view->colorItem() ? Target::Color : Target::Scalar, i);
    return removeCurrentPoint();
  };
  d.view->onDeleteKey = [this] { return removeCurrentPoint(); };

  auto observe = [&](vtkObject* o, unsigned long event, auto method) {
    d.observers.emplace_back(o, o->AddObserver(event, this, method));
  };
  observe(d.view->scalarFunction(), vtkCommand::ModifiedEvent, &TransferFunctionEditor::onVTKModified);
  observe(d.view->colorFunction(), vtkCommand::ModifiedEvent, &TransferFunctionEditor::onVTKModified);
  observe(d.view->valueItem(), vtkControlPointsItem::CurrentPointChangedEvent,
          &TransferFunctionEditor::onVTKEvent);
  if (d.view->colorItem()) {
    observe(d.view->colorItem(), vtkControlPointsItem::CurrentPointChangedEvent,
            &TransferFunctionEditor::onVTKEvent);
    observe(d.view->colorItem(), vtkControlPointsItem::CurrentPointEditEvent,
            &TransferFunctionEditor::onVTKEvent);
  }
  updateNumericRow();
}

TransferFunctionEditor::~TransferFunctionEditor() {
  for (auto& [object, tag] : d_->observers) object->RemoveObserver(tag);
}

void TransferFunctionEditor::onVTKModified(vtkObject*, unsigned long, void*) {
  if (d_->updating) return;
  d_->view->requestRender();
  if (d_->mouseDown)
    updateNumericRow(); // follows the drag; the change is committed at the release
  else
    scheduleCommit();
}

void TransferFunctionEditor::onVTKEvent(vtkObject* caller, unsigned long event, void*) {
  if (d_->updating) return;
  auto* item = static_cast<vtkControlPointsItem*>(caller);
  if (event == vtkControlPointsItem::CurrentPointEditEvent) {
    // Deferred: a modal dialog inside VTK's event handling loses the button release (as ParaView notes).
    QTimer::singleShot(100, this, [this] { editColorDialog(); });
    return;
  }
  onVTKCurrentPoint(item);
}

void TransferFunctionEditor::onVTKCurrentPoint(vtkControlPointsItem* item) {
  Impl& d = *d_;
  const Target t = item == d.view->colorItem() ? Target::Color : Target::Scalar;
  const int i = static_cast<int>(item->GetCurrentPoint());
  if (i < 0) {
    if (d.target != t) return;
    d.target = Target::None;
    d.index = -1;
  } else {
    d.target = t;
    d.index = i;
    // One selected point across both charts.
    if (vtkControlPointsItem* other = d.item(t == Target::Color ? Target::Scalar : Target::Color)) {
      d.updating = true;
      other->SetCurrentPoint(-1);
      d.updating = false;
    }
  }
  updateNumericRow();
  emit currentPointChanged();
}

TransferFunctionEditor::Mode TransferFunctionEditor::mode() const {
  return d_->mode;
}

void TransferFunctionEditor::setFunctions(const ColorFunction& color, const ScalarFunction& scalar) {
  Impl& d = *d_;
  d.updating = true;
  for (Target t : {Target::Scalar, Target::Color})
    if (vtkControlPointsItem* item = d.item(t)) item->SetCurrentPoint(-1);
  d.target = Target::None;
  d.index = -1;
  if (d.mode != Mode::Opacity) lao::vtk::toVTK(color, d.view->colorFunction());
  lao::vtk::toVTK(scalar, d.view->scalarFunction());
  d.updating = false;
  d.commitPending = false;
  d.committedColor = colorFunction();
  d.committedScalar = scalarFunction();
  updateNumericRow();
  d.view->requestRender();
}

void TransferFunctionEditor::setScalarFunction(const ScalarFunction& scalar) {
  setFunctions(colorFunction(), scalar);
}

ColorFunction TransferFunctionEditor::colorFunction() const {
  if (d_->mode == Mode::Opacity) return {};
  return lao::vtk::fromVTK(d_->view->colorFunction());
}

ScalarFunction TransferFunctionEditor::scalarFunction() const {
  return lao::vtk::fromVTK(d_->view->scalarFunction());
}

void TransferFunctionEditor::setRange(double lo, double hi) {
  d_->view->setRange(lo, hi);
  updateNumericRow();
}
double TransferFunctionEditor::rangeLo() const {
  return d_->view->rangeLo();
}
double TransferFunctionEditor::rangeHi() const {
  return d_->view->rangeHi();
}

void TransferFunctionEditor::setHistogram(const std::vector<double>& counts, double lo, double hi) {
  d_->view->setHistogram(counts, lo, hi);
}

TransferFunctionEditor::Target TransferFunctionEditor::currentTarget() const {
  return d_->target;
}
int TransferFunctionEditor::currentPoint() const {
  return d_->index;
}

void TransferFunctionEditor::selectPoint(Target target, int index) {
  Impl& d = *d_;
  vtkControlPointsItem* item = d.item(target);
  if (!item || index < 0 || index >= d.count(target)) {
    target = Target::None;
    index = -1;
  }
  for (Target t : {Target::Scalar, Target::Color})
    if (vtkControlPointsItem* other = d.item(t)) {
      d.updating = true;
      other->SetCurrentPoint(t == target ? index : -1);
      d.updating = false;
    }
  d.target = target;
  d.index = index;
  updateNumericRow();
  emit currentPointChanged();
}

bool TransferFunctionEditor::setCurrentX(double hu) {
  Impl& d = *d_;
  const int n = d.count(d.target);
  if (d.index < 0 || d.index >= n) return false;
  double x = std::clamp(hu, rangeLo(), rangeHi());
  if (d.index > 0) x = std::max(x, d.nodeX(d.target, d.index - 1));
  if (d.index + 1 < n) x = std::min(x, d.nodeX(d.target, d.index + 1));
  double v[6] = {0, 0, 0, 0, 0, 0};
  d.updating = true;
  if (d.target == Target::Scalar) {
    d.view->scalarFunction()->GetNodeValue(d.index, v);
    v[0] = x;
    d.view->scalarFunction()->SetNodeValue(d.index, v);
  } else {
    d.view->colorFunction()->GetNodeValue(d.index, v);
    v[0] = x;
    d.view->colorFunction()->SetNodeValue(d.index, v);
  }
  d.updating = false;
  commit();
  updateNumericRow();
  d.view->requestRender();
  return true;
}

bool TransferFunctionEditor::setCurrentValue(double y) {
  Impl& d = *d_;
  if (d.target != Target::Scalar || d.index < 0 || d.index >= d.count(d.target)) return false;
  double v[4] = {0, 0, 0, 0};
  d.updating = true;
  d.view->scalarFunction()->GetNodeValue(d.index, v);
  v[1] = std::clamp(y, 0.0, 1.0);
  d.view->scalarFunction()->SetNodeValue(d.index, v);
  d.updating = false;
  commit();
  updateNumericRow();
  d.view->requestRender();
  return true;
}

bool TransferFunctionEditor::setCurrentColor(double r, double g, double b) {
  Impl& d = *d_;
  if (d.target != Target::Color || d.index < 0 || d.index >= d.count(d.target)) return false;
  double v[6] = {0, 0, 0, 0, 0, 0};
  d.updating = true;
  d.view->colorFunction()->GetNodeValue(d.index, v);
  v[1] = std::clamp(r, 0.0, 1.0);
  v[2] = std::clamp(g, 0.0, 1.0);
  v[3] = std::clamp(b, 0.0, 1.0);
  d.view->colorFunction()->SetNodeValue(d.index, v);
  d.updating = false;
  commit();
  updateNumericRow();
  d.view->requestRender();
  return true;
}

bool TransferFunctionEditor::removeCurrentPoint() {
  Impl& d = *d_;
  vtkControlPointsItem* item = d.item(d.target);
  const Target target = d.target;
  const int index = d.index;
  const int before = d.count(target);
  if (!item || index < 0 || index >= before) return false;
  d.updating = true;
  item->SetCurrentPoint(-1);
  item->RemovePoint(static_cast<vtkIdType>(index));
  d.updating = false;
  if (d.count(target) == before) { // refused (VTK keeps two points at least): keep the selection
    selectPoint(target, index);
    return false;
  }
  d.target = Target::None;
  d.index = -1;
  commit();
  updateNumericRow();
  d.view->requestRender();
  emit currentPointChanged();
  return true;
}

void TransferFunctionEditor::commit() {
  Impl& d = *d_;
  d.commitPending = false;
  ColorFunction c = colorFunction();
  ScalarFunction s = scalarFunction();
  if (c == d.committedColor && s == d.committedScalar) return;
  d.committedColor = std::move(c);
  d.committedScalar = std::move(s);
  emit changed();
}

void TransferFunctionEditor::scheduleCommit() {
  if (d_->commitPending) return;
  d_->commitPending = true;
  QTimer::singleShot(0, this, [this] {
    if (d_->commitPending && !d_->mouseDown) commit();
  });
}

void TransferFunctionEditor::updateNumericRow() {
  Impl& d = *d_;
  if (d.index >= d.count(d.target)) {
    d.target = Target::None;
    d.index = -1;
  }
  const bool any = d.target != Target::None;
  const bool isColor = d.target == Target::Color;
  double v[6] = {0, 0, 0, 0, 0, 0};
  if (d.target == Target::Scalar) d.view->scalarFunction()->GetNodeValue(d.index, v);
  if (isColor) d.view->colorFunction()->GetNodeValue(d.index, v);
  const bool wasUpdating = d.updating;
  d.updating = true;
  // A value point has no colour of its own and a colour point no value: the row shows what the selected
  // point has (the value box when nothing is selected).
  d.x->setEnabled(any);
  d.y->setEnabled(any && !isColor);
  d.valueLabel->setVisible(!isColor);
  d.y->setVisible(!isColor);
  if (d.rgbLabel) d.rgbLabel->setVisible(isColor);
  d.removeButton->setEnabled(any);
  if (any) d.x->setValue(v[0]);
  if (any && !isColor) d.y->setValue(v[1]);
  for (int c = 0; c < 3 && d.rgb[0]; ++c) {
    d.rgb[c]->setEnabled(isColor);
    d.rgb[c]->setVisible(isColor);
    if (isColor) d.rgb[c]->setValue(v[1 + c]);
  }
  if (d.colorButton) {
    d.colorButton->setEnabled(isColor);
    d.colorButton->setVisible(isColor);
    d.colorButton->setIcon(isColor ? swatch(v[1], v[2], v[3]) : swatch(0.85, 0.85, 0.85));
  }
  d.updating = wasUpdating;
}

void TransferFunctionEditor::editColorDialog() {
  Impl& d = *d_;
  if (d.target != Target::Color || d.index < 0) return;
  double v[6] = {0, 0, 0, 0, 0, 0};
  d.view->colorFunction()->GetNodeValue(d.index, v);
  d.view->interactor()->Disable();
  const QColor c = QColorDialog::getColor(QColor::fromRgbF(v[1], v[2], v[3]), this, tr("Point colour"),
                                          QColorDialog::DontUseNativeDialog);
  // The dialog may have swallowed the release of the double click that opened it.
  if (vtkControlPointsItem* item = d.view->colorItem()) {
    vtkContextMouseEvent release;
    release.SetButton(vtkContextMouseEvent::LEFT_BUTTON);
    item->MouseButtonReleaseEvent(release);
  }
  d.mouseDown = false;
  QTimer::singleShot(100, this, [this] { d_->view->interactor()->Enable(); });
  if (c.isValid()) setCurrentColor(c.redF(), c.greenF(), c.blueF());
}

TransferFunctionView* TransferFunctionEditor::view() const {
  return d_->view;
}
vtkPiecewiseFunction* TransferFunctionEditor::vtkScalar() const {
  return d_->view->scalarFunction();
}
vtkColorTransferFunction* TransferFunctionEditor::vtkColor() const {
  return d_->view->colorFunction();
}
vtkControlPointsItem* TransferFunctionEditor::scalarItem() const {
  return d_->view->valueItem();
}
vtkControlPointsItem* TransferFunctionEditor::colorItem() const {
  return d_->view->colorItem();
}
QDoubleSpinBox* TransferFunctionEditor::xBox() const {
  return d_->x;
}
QDoubleSpinBox* TransferFunctionEditor::valueBox() const {
  return d_->y;
}
QDoubleSpinBox* TransferFunctionEditor::colorBox(int c) const {
  return c >= 0 && c < 3 ? d_->rgb[c] : nullptr;
}

} // namespace lao::widgets
