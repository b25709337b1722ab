#pragma once
// Fixture of the Slicer-mode tests: VTK output goes to vtkTestingOutputWindow, and a test that leaves more
// or fewer warnings and errors than it announced (expectVTKMessages) fails, as Slicer's own tests do with
// WITH_VTK_ERROR_OUTPUT_CHECK.
#include "LAOCore/VolumeProperty.h"
#include "LAOVTK/VTKAdapters.h"

#include <vtkMRMLScalarVolumeNode.h>
#include <vtkMRMLScene.h>
#include <vtkMRMLVolumePropertyNode.h>

#include <vtkColorTransferFunction.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkTestingOutputWindow.h>
#include <vtkVolumeProperty.h>

#include <gtest/gtest.h>

namespace lao::test {

// A CT as 3D Slicer holds it: a scalar volume node with the geometry in IJKToRAS and the image at origin 0,
// spacing 1, no direction.
inline vtkMRMLScalarVolumeNode* addVolumeNode(vtkMRMLScene* scene, const Volume& ct, const char* name) {
  auto* volume =
      vtkMRMLScalarVolumeNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLScalarVolumeNode", name));
  vtkSmartPointer<vtkImageData> image = lao::vtk::toImageData(ct);
  image->SetOrigin(0, 0, 0);
  image->SetSpacing(1, 1, 1);
  vtkNew<vtkMatrix3x3> identity;
  image->SetDirectionMatrix(identity);
  volume->SetIJKToRASMatrix(lao::vtk::ijkToRAS(ct.geometry));
  volume->SetAndObserveImageData(image);
  return volume;
}

// A volume property node with the main TF, set through the node (which then observes the functions), and
// the opacity unit distance (in voxels, as Slicer's volume rendering reads it).
inline vtkMRMLVolumePropertyNode* addVolumePropertyNode(vtkMRMLScene* scene, const VolumeProperty& tf,
                                                        double unitDistance) {
  auto* property =
      vtkMRMLVolumePropertyNode::SafeDownCast(scene->AddNewNodeByClass("vtkMRMLVolumePropertyNode"));
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  lao::vtk::toVTK(tf.color, color);
  lao::vtk::toVTK(tf.scalarOpacity, opacity);
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->GetVolumeProperty()->SetScalarOpacityUnitDistance(unitDistance);
  return property;
}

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
