#pragma once
// Fixture of the module tests: a qSlicerApplication made by ModuleTestMain.cxx (3D Slicer's own, under
// Xvfb), VTK output in vtkTestingOutputWindow and Qt messages counted; a test fails on any VTK or Qt
// warning or error it did not announce (expectMessages), as Slicer's tests do with
// WITH_VTK_ERROR_OUTPUT_CHECK.
#include "SlicerTest.h"

#include <gtest/gtest.h>

#include <functional>

namespace lao::test {

int qtWarnings(); // qWarning / qCritical since the application started
// Runs f after the tests, while the application still exists (what the tests made once goes before it).
void atApplicationExit(std::function<void()> f);

class ModuleTest : public ::testing::Test {
protected:
  void SetUp() override {
    vtkTestingOutputWindow::GetInstance()->ResetNumberOfLoggedMessages();
    qt0_ = qtWarnings();
  }
  void TearDown() override {
    EXPECT_EQ(vtkTestingOutputWindow::GetInstance()->GetNumberOfLoggedWarningErrorMessages() +
                  (qtWarnings() - qt0_),
              expected_)
        << "VTK or Qt warning/error messages (see the output above)";
  }
  void expectMessages(int n) { expected_ += n; }

private:
  int qt0_ = 0, expected_ = 0;
};

} // namespace lao::test
