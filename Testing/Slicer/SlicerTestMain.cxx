// GoogleTest main of the Slicer-mode tests: installs vtkTestingOutputWindow before any test runs.
#include "SlicerTest.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  vtkTestingOutputWindow::GetInstance();
  return RUN_ALL_TESTS();
}
