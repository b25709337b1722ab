#pragma once
// Shared by the LAOWidgets tests: an X display check (every test skips without one, saying so) and counters
// of VTK errors/warnings (a vtkOutputWindow) and Qt warnings/criticals (a message handler), installed in
// main() before the QApplication, as 3D Slicer's tests do with WITH_VTK_ERROR_OUTPUT_CHECK.
#include <gtest/gtest.h>

#include <string>

namespace lao::widgets::testing {

bool haveDisplay();
const std::string& noDisplayReason();
int vtkErrors();                // vtkErrorMacro / vtkWarningMacro / vtkGenericWarningMacro output so far
int qtWarnings();               // qWarning / qCritical / qFatal so far
void processEvents(int ms = 0); // event loop turns (and waits ms), so deferred commits and renders run

// A fixture whose tests skip without a display and fail when a VTK or Qt warning appeared during them.
class WidgetTest : public ::testing::Test {
protected:
  void SetUp() override;
  void TearDown() override;
  void forgiveMessages(); // messages so far are expected (the counters' own test)

private:
  int vtk0_ = 0, qt0_ = 0;
  bool skipped_ = false;
};

} // namespace lao::widgets::testing
