#pragma once
// Fixture of the Slicer-mode tests: VTK output goes to vtkTestingOutputWindow, and a test that leaves more
// or fewer warnings and errors than it announced (expectVTKMessages) fails, as Slicer's own tests do with
// WITH_VTK_ERROR_OUTPUT_CHECK.
#include <vtkTestingOutputWindow.h>

#include <gtest/gtest.h>

namespace lao::test {
class SlicerTest : public ::testing::Test {
protected:
  void SetUp() override { vtkTestingOutputWindow::GetInstance()->ResetNumberOfLoggedMessages(); }
  void TearDown() override {
    EXPECT_EQ(logged(), expected_) << "VTK warning/error messages (see the output above)";
  }
  // Warnings and errors the test provokes on purpose.
  void expectVTKMessages(int n) { expected_ += n; }
  static int logged() {
    return vtkTestingOutputWindow::GetInstance()->GetNumberOfLoggedWarningErrorMessages();
  }

private:
  int expected_ = 0;
};
} // namespace lao::test
