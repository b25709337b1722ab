#ifndef __qSlicerLAOModuleWidget_h
#define __qSlicerLAOModuleWidget_h
// Module panel: input volume, parameter node, radius and offset. The parameter node is the only state;
// the widget writes to it and redraws from it (on its ModifiedEvent).

#include "qSlicerLAOModuleExport.h"

// Slicer includes
#include <qSlicerAbstractModuleWidget.h>

class qSlicerLAOModuleWidgetPrivate;
class vtkMRMLNode;

class Q_SLICER_QTMODULES_LAO_EXPORT qSlicerLAOModuleWidget : public qSlicerAbstractModuleWidget {
  Q_OBJECT

public:
  typedef qSlicerAbstractModuleWidget Superclass;
  explicit qSlicerLAOModuleWidget(QWidget* parent = nullptr);
  ~qSlicerLAOModuleWidget() override;

public slots:
  /// Accepts only vtkMRMLLAOParametersNode (or null).
  void setParameterNode(vtkMRMLNode* node);
  void updateWidgetFromMRML();

protected slots:
  void onVolumeNodeChanged(vtkMRMLNode* node);
  void onRadiusChanged(double radius);
  void onOffsetChanged(double offset);

protected:
  QScopedPointer<qSlicerLAOModuleWidgetPrivate> d_ptr;
  void setup() override;

private:
  Q_DECLARE_PRIVATE(qSlicerLAOModuleWidget)
  Q_DISABLE_COPY(qSlicerLAOModuleWidget)
};

#endif
