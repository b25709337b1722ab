#include "LAOWidgets/TransferFunctionView.h"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartXY.h>
#include <vtkColorTransferControlPointsItem.h>
#include <vtkColorTransferFunction.h>
#include <vtkColorTransferFunctionItem.h>
#include <vtkCommand.h>
#include <vtkCompositeControlPointsItem.h>
#include <vtkCompositeTransferFunctionItem.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPen.h>
#include <vtkPiecewiseControlPointsItem.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPiecewiseFunctionItem.h>
#include <vtkPlotBar.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkTooltipItem.h>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QTimer>

#include <algorithm>
#include <cmath>

namespace lao::widgets {

namespace {
// Margins around the charts, logical pixels: room for the value axis labels on the left, the HU labels at
// the bottom, and half a control point on the other sides.
constexpr float kLeft = 40.0f, kRight = 14.0f, kTop = 9.0f, kBottom = 20.0f;
constexpr float kColorBar = 18.0f, kGap = 8.0f;
constexpr float kPickRadius = 8.0f; // logical pixels, as VTK's 6 px point radius x 1.3 tolerance

void setFontSize(vtkAxis* axis, int size) {
  axis->GetLabelProperties()->SetFontSize(size);
  axis->GetLabelProperties()->SetColor(0.15, 0.15, 0.15);
}
} // namespace

struct TransferFunctionView::Impl {
  bool withColor = false;
  double lo = -1024.0, hi = 3071.0;
  int bins = 0;
  bool renderPending = false;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkContextView> view;
  vtkNew<vtkPiecewiseFunction> scalar;
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkChartXY> valueChart;
  vtkSmartPointer<vtkChartXY> colorChart;
  vtkSmartPointer<vtkControlPointsItem> valueItem, colorItem;
  vtkSmartPointer<vtkScalarsToColorsItem> valueFill, colorBar; // the functions drawn
  vtkNew<vtkPlotBar> histogram;
  vtkNew<vtkTable> histogramTable;
  unsigned long observers[2] = {0, 0};
};

// A chart that is only a frame for its items: fixed axes, no pan, zoom, selection, legend or tooltip.
static void setupChart(vtkChartXY* chart, bool valueLabels, bool huLabels) {
  chart->SetLayoutStrategy(vtkChart::AXES_TO_RECT);
  chart->SetAutoAxes(false);
  chart->SetShowLegend(false);
  chart->SetZoomWithMouseWheel(false);
  chart->SetRenderEmpty(true);
  for (int action : {vtkChart::PAN, vtkChart::ZOOM, vtkChart::ZOOM_AXIS, vtkChart::SELECT,
                     vtkChart::SELECT_POLYGON, vtkChart::CLICK_AND_DRAG})
    chart->SetActionToButton(action, -1);
  chart->SetClickActionToButton(vtkChart::SELECT, -1);
  chart->SetClickActionToButton(vtkChart::NOTIFY, -1);
  if (chart->GetTooltip()) chart->GetTooltip()->SetVisible(false);
  for (int i = 0; i < 4; ++i) {
    vtkAxis* axis = chart->GetAxis(i);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetVisible(false);
    setFontSize(axis, 10);
  }
  vtkAxis* left = chart->GetAxis(vtkAxis::LEFT);
  left->SetRange(0.0, 1.0);
  if (valueLabels) {
    left->SetVisible(true);
    left->SetTitle("");
    vtkNew<vtkDoubleArray> ticks;
    vtkNew<vtkStringArray> labels;
    for (double t : {0.0, 0.5, 1.0}) {
      ticks->InsertNextValue(t);
      labels->InsertNextValue(t == 0.5 ? "0.5" : (t == 0.0 ? "0" : "1"));
    }
    left->SetCustomTickPositions(ticks, labels);
    left->SetGridVisible(true);
    left->GetGridPen()->SetColor(225, 225, 225);
  }
  vtkAxis* bottom = chart->GetAxis(vtkAxis::BOTTOM);
  bottom->SetVisible(true);
  bottom->SetTitle("");
  bottom->SetLabelsVisible(huLabels);
  bottom->SetTicksVisible(huLabels);
  bottom->SetGridVisible(valueLabels);
  bottom->GetGridPen()->SetColor(225, 225, 225);
}

TransferFunctionView::TransferFunctionView(bool withColor, QWidget* parent)
    : QVTKOpenGLNativeWidget(parent), d_(std::make_unique<Impl>()) {
  Impl& d = *d_;
  d.withColor = withColor;
  setRenderWindow(d.window.Get());
  d.view->SetRenderWindow(d.window);
  d.view->SetInteractor(interactor());
  d.view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  setFocusPolicy(Qt::StrongFocus);

  d.scalar->ClampingOn();
  d.color->ClampingOn();
  d.color->SetColorSpaceToRGB();

  // The histogram first: drawn behind the function and its points, never picked.
  vtkNew<vtkFloatArray> hx, hy;
  hx->SetName("HU");
  hy->SetName("count");
  d.histogramTable->AddColumn(hx);
  d.histogramTable->AddColumn(hy);
  d.histogram->SetInputData(d.histogramTable, 0, 1);
  d.histogram->SetColor(0.84, 0.86, 0.89);
  d.histogram->GetPen()->SetColorF(0.84, 0.86, 0.89); // outlines in the bar colour: no seams
  d.histogram->GetPen()->SetWidth(1.0f);
  d.histogram->SetInteractive(false);
  d.histogram->SetSelectable(false);
  d.histogram->SetVisible(false);
  d.valueChart->AddPlot(d.histogram);

  setupChart(d.valueChart, true, !withColor);
  if (withColor) {
    vtkNew<vtkCompositeTransferFunctionItem> fill;
    fill->SetColorTransferFunction(d.color);
    fill->SetOpacityFunction(d.scalar);
    fill->SetMaskAboveCurve(true);
    fill->SetInteractive(false);
    d.valueChart->AddPlot(fill);
    d.valueFill = fill;
    vtkNew<vtkCompositeControlPointsItem> points;
    points->SetPointsFunction(vtkCompositeControlPointsItem::OpacityPointsFunction);
    points->SetColorTransferFunction(d.color);
    points->SetOpacityFunction(d.scalar);
    points->SetColorFill(true);
    d.valueItem = points;

    d.colorChart = vtkSmartPointer<vtkChartXY>::New();
    setupChart(d.colorChart, false, true);
    vtkNew<vtkColorTransferFunctionItem> bar;
    bar->SetColorTransferFunction(d.color);
    bar->SetInteractive(false);
    d.colorChart->AddPlot(bar);
    d.colorBar = bar;
    vtkNew<vtkColorTransferControlPointsItem> colorPoints;
    colorPoints->SetColorTransferFunction(d.color);
    colorPoints->SetColorFill(true);
    d.colorItem = colorPoints;
    d.colorChart->AddPlot(colorPoints);
  } else {
    vtkNew<vtkPiecewiseFunctionItem> fill;
    fill->SetPiecewiseFunction(d.scalar);
    fill->SetColor(0.50, 0.66, 0.88);
    fill->SetMaskAboveCurve(true);
    fill->SetInteractive(false);
    d.valueChart->AddPlot(fill);
    d.valueFill = fill;
    vtkNew<vtkPiecewiseControlPointsItem> points;
    points->SetPiecewiseFunction(d.scalar);
    d.valueItem = points;
  }
  d.valueChart->AddPlot(d.valueItem);
  d.view->GetScene()->AddItem(d.valueChart);
  if (d.colorChart) d.view->GetScene()->AddItem(d.colorChart);

  for (vtkControlPointsItem* item : {d.valueItem.Get(), d.colorItem.Get()}) {
    if (!item) continue;
    item->SetEndPointsXMovable(true);
    item->SetEndPointsYMovable(true);
    item->SetEndPointsRemovable(true);
    item->SetShowLabels(false);
  }
  d.observers[0] =
      d.scalar->AddObserver(vtkCommand::ModifiedEvent, this, &TransferFunctionView::onFunctionModified);
  d.observers[1] =
      d.color->AddObserver(vtkCommand::ModifiedEvent, this, &TransferFunctionView::onFunctionModified);
  updateVisibility();
  setRange(d.lo, d.hi);
  setMinimumHeight(withColor ? 150 : 120);
}

TransferFunctionView::~TransferFunctionView() {
  d_->scalar->RemoveObserver(d_->observers[0]);
  d_->color->RemoveObserver(d_->observers[1]);
}

// VTK 9.1's vtkColorTransferFunctionItem and vtkCompositeTransferFunctionItem sample an empty colour
// function into a texture they never fill (random colours over the range): such items are hidden.
void TransferFunctionView::updateVisibility() {
  Impl& d = *d_;
  const bool color = d.color->GetSize() > 0, scalar = d.scalar->GetSize() > 0;
  if (d.colorBar) d.colorBar->SetVisible(color);
  if (d.valueFill) d.valueFill->SetVisible(scalar && (color || !d.withColor));
}

vtkPiecewiseFunction* TransferFunctionView::scalarFunction() const {
  return d_->scalar;
}
vtkColorTransferFunction* TransferFunctionView::colorFunction() const {
  return d_->color;
}
vtkChartXY* TransferFunctionView::valueChart() const {
  return d_->valueChart;
}
vtkChartXY* TransferFunctionView::colorChart() const {
  return d_->colorChart;
}
vtkControlPointsItem* TransferFunctionView::valueItem() const {
  return d_->valueItem;
}
vtkControlPointsItem* TransferFunctionView::colorItem() const {
  return d_->colorItem;
}
bool TransferFunctionView::hasColor() const {
  return d_->withColor;
}
double TransferFunctionView::rangeLo() const {
  return d_->lo;
}
double TransferFunctionView::rangeHi() const {
  return d_->hi;
}
int TransferFunctionView::histogramBins() const {
  return d_->bins;
}

void TransferFunctionView::setRange(double lo, double hi) {
  Impl& d = *d_;
  if (!(hi > lo)) hi = lo + 1.0;
  d.lo = lo;
  d.hi = hi;
  for (vtkChartXY* chart : {d.valueChart.Get(), d.colorChart.Get()}) {
    if (!chart) continue;
    chart->GetAxis(vtkAxis::BOTTOM)->SetRange(lo, hi);
    chart->GetAxis(vtkAxis::TOP)->SetRange(lo, hi);
  }
  // Valid bounds clamp added and dragged points to the HU range; user bounds make the whole chart the
  // items' hit area (clicking anywhere adds a point), whatever the points' own extent.
  for (vtkControlPointsItem* item : {d.valueItem.Get(), d.colorItem.Get()}) {
    if (!item) continue;
    item->SetValidBounds(lo, hi, 0.0, 1.0);
    item->SetUserBounds(lo, hi, 0.0, 1.0);
  }
  // The functions are drawn over the whole range (constant beyond their end points, as lao evaluates them),
  // not only over their own nodes' extent.
  for (vtkScalarsToColorsItem* item : {d.valueFill.Get(), d.colorBar.Get()})
    if (item) item->SetUserBounds(lo, hi, 0.0, 1.0);
  requestRender();
}

void TransferFunctionView::setHistogram(const std::vector<double>& counts, double lo, double hi) {
  Impl& d = *d_;
  const int n = static_cast<int>(counts.size());
  double top = 0.0;
  for (double c : counts) top = std::max(top, c);
  d.bins = top > 0.0 && hi > lo ? n : 0;
  d.histogramTable->SetNumberOfRows(d.bins);
  const double width = d.bins ? (hi - lo) / d.bins : 1.0;
  for (int i = 0; i < d.bins; ++i) {
    const double c = std::max(0.0, counts[static_cast<std::size_t>(i)]);
    d.histogramTable->SetValue(i, 0, lo + (i + 0.5) * width);
    d.histogramTable->SetValue(i, 1, std::log1p(c) / std::log1p(top));
  }
  d.histogramTable->Modified();
  d.histogram->SetWidth(static_cast<float>(width));
  d.histogram->SetVisible(d.bins > 0);
  requestRender();
}

void TransferFunctionView::requestRender() {
  if (d_->renderPending) return;
  d_->renderPending = true;
  QTimer::singleShot(0, this, [this] {
    d_->renderPending = false;
    if (isVisible()) renderWindow()->Render();
  });
}

void TransferFunctionView::resizeEvent(QResizeEvent* e) {
  QVTKOpenGLNativeWidget::resizeEvent(e);
  layoutCharts();
}

// Scene coordinates are physical pixels with y up.
void TransferFunctionView::layoutCharts() {
  Impl& d = *d_;
  const float s = static_cast<float>(devicePixelRatioF());
  const float w = std::max(10.0f, width() - kLeft - kRight);
  const float h = static_cast<float>(height());
  const float valueY = d.withColor ? kBottom + kColorBar + kGap : kBottom;
  d.valueChart->SetSize(vtkRectf(kLeft * s, valueY * s, w * s, std::max(10.0f, h - valueY - kTop) * s));
  if (d.colorChart) d.colorChart->SetSize(vtkRectf(kLeft * s, kBottom * s, w * s, kColorBar * s));
  requestRender();
}

QPointF TransferFunctionView::widgetPositionOf(vtkControlPointsItem* item, double x, double y) const {
  const Impl& d = *d_;
  const bool color = item && item == d.colorItem.Get();
  const float w = std::max(10.0f, width() - kLeft - kRight);
  const float valueY = d.withColor ? kBottom + kColorBar + kGap : kBottom;
  const float y0 = color ? kBottom : valueY;
  const float ch = color ? kColorBar : std::max(10.0f, height() - valueY - kTop);
  const double px = kLeft + (x - d.lo) / (d.hi - d.lo) * w;
  const double py = height() - (y0 + y * ch);
  return {px, py};
}

QPointF TransferFunctionView::widgetPosition(vtkControlPointsItem* item, int index) const {
  double p[4] = {0, 0, 0, 0};
  item->GetControlPoint(index, p);
  return widgetPositionOf(item, p[0], p[1]);
}

int TransferFunctionView::pointAt(const QPointF& pos, vtkControlPointsItem** which) const {
  int best = -1;
  double bestDist = kPickRadius * kPickRadius;
  for (vtkControlPointsItem* item : {d_->valueItem.Get(), d_->colorItem.Get()}) {
    if (!item) continue;
    for (int i = 0; i < item->GetNumberOfPoints(); ++i) {
      const QPointF q = widgetPosition(item, i) - pos;
      const double dist = q.x() * q.x() + q.y() * q.y();
      if (dist <= bestDist) {
        bestDist = dist;
        best = i;
        if (which) *which = item;
      }
    }
  }
  return best;
}

bool TransferFunctionView::event(QEvent* e) {
  switch (e->type()) {
  case QEvent::MouseButtonPress:
  case QEvent::MouseButtonDblClick: {
    auto* m = static_cast<QMouseEvent*>(e);
    e->accept();
    // VTK's right button toggles selections and its middle button deletes; this editor removes with the
    // right button (or Delete) and has no selections.
    if (m->button() == Qt::RightButton) {
      if (onRightPress) onRightPress(m->localPos());
      return true;
    }
    if (m->button() != Qt::LeftButton) return true;
    if (onPress) onPress();
    QVTKOpenGLNativeWidget::event(e);
    e->accept(); // an ignored press would travel up to the panel
    return true;
  }
  case QEvent::MouseButtonRelease: {
    auto* m = static_cast<QMouseEvent*>(e);
    if (m->button() == Qt::LeftButton) {
      QVTKOpenGLNativeWidget::event(e);
      if (onRelease) onRelease();
    }
    e->accept();
    return true;
  }
  case QEvent::MouseMove:
    QVTKOpenGLNativeWidget::event(e);
    e->accept();
    return true;
  case QEvent::KeyPress:
  case QEvent::KeyRelease: {
    auto* k = static_cast<QKeyEvent*>(e);
    if (k->key() == Qt::Key_Delete || k->key() == Qt::Key_Backspace) {
      if (e->type() == QEvent::KeyPress && onDeleteKey) onDeleteKey();
      e->accept();
      return true;
    }
    break;
  }
  case QEvent::Wheel:
    return QWidget::event(e); // no zoom: the panel scrolls
  default:
    break;
  }
  return QVTKOpenGLNativeWidget::event(e);
}

} // namespace lao::widgets
