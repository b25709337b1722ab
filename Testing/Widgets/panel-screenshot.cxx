// Shows LAOPanel with the ct-bone preset and a synthetic CT-like histogram and writes the panel to a PNG, so
// the panel can be looked at without a desktop:
//   xvfb-run -a -s "-screen 0 1280x1024x24" lao-panel-screenshot panel.png [preset [width]]
#include "LAOIO/Presets.h"
#include "LAOWidgets/LAOPanel.h"
#include "LAOWidgets/ParametersModel.h"
#include "LAOWidgets/TransferFunctionEditor.h"

#include <QVTKOpenGLNativeWidget.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QImage>
#include <QPixmap>
#include <QSurfaceFormat>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <vector>

namespace {
// Air, fat, soft tissue and a bone tail, as counts over [-1024, 3071] HU.
std::vector<double> syntheticHistogram(int bins, double lo, double hi) {
  std::vector<double> h(static_cast<std::size_t>(bins));
  auto peak = [](double x, double mu, double sigma, double n) {
    return n * std::exp(-0.5 * (x - mu) * (x - mu) / (sigma * sigma));
  };
  for (int i = 0; i < bins; ++i) {
    const double x = lo + (i + 0.5) * (hi - lo) / bins;
    h[static_cast<std::size_t>(i)] = peak(x, -1000, 20, 4e6) + peak(x, -90, 30, 3e5) + peak(x, 40, 25, 1e6) +
                                     peak(x, 400, 250, 4e4) + (x > 200 && x < 1800 ? 2e3 : 0.0) + 5.0;
  }
  return h;
}

void wait(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
}
} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: lao-panel-screenshot OUT.png [preset [width]]\n";
    return 2;
  }
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  try {
    const lao::Preset preset = lao::findPreset(argc > 2 ? argv[2] : "ct-bone");
    lao::widgets::ParametersModel model;
    model.setVolumeProperty(preset.volumeProperty);
    model.setParameters(preset.lao);
    lao::widgets::LAOPanel panel(&model);
    const double lo = -1024, hi = 3071;
    panel.setRange(lo, hi);
    panel.setHistogram(syntheticHistogram(256, lo, hi), lo, hi);
    panel.setLODInfo("auto LOD: 31% of the blocks at full resolution, data 4.1x smaller (example text)");
    panel.setEngineInfo("CPU: the OpenGL renderer is llvmpipe, a software rasterizer (example text)");
    panel.mainEditor()->selectPoint(lao::widgets::TransferFunctionEditor::Target::Scalar, 2);
    panel.setWindowTitle(QString::fromStdString("LAO panel: " + preset.name));
    const int width = argc > 3 ? std::atoi(argv[3]) : 0;
    panel.resize(width > 0 ? QSize(width, panel.sizeHint().height())
                           : panel.sizeHint().expandedTo(QSize(460, 0)));
    panel.show();
    wait(500);
    const QImage image = panel.grab().toImage();
    if (!image.save(QString::fromLocal8Bit(argv[1]))) {
      std::cerr << "cannot write " << argv[1] << "\n";
      return 1;
    }
    std::cout << argv[1] << ": " << image.width() << "x" << image.height() << " (minimum "
              << panel.minimumSizeHint().width() << "x" << panel.minimumSizeHint().height() << ")\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
