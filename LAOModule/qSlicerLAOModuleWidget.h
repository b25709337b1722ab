#ifndef __qSlicerLAOModuleWidget_h
#define __qSlicerLAOModuleWidget_h
// Module panel: input volume and parameters node selectors, a preset selector, the Widgets/ TF editors and
// LAO controls (lao::widgets::LAOPanel) bound to the parameters node and the main volume property node,
// progress, and "show in 3D views". The nodes are the only state: panel edits go to them (one write per
// committed edit), node changes redraw the panel. A timer steps the logic (progressive LAO, Eq. 9) on the
// main thread while the light of the current state is incomplete.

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
  /// Accepts only vtkMRMLLAOParametersNode (or null); makes it the logic's active node.
  void setParameterNode(vtkMRMLNode* node);
  void updateWidgetFromMRML();
  void applyPreset(const QString& name);
  void setShowInThreeDViews(bool show);

protected slots:
  void onVolumeNodeChanged(vtkMRMLNode* node);
  void onPanelParametersChanged();
  void onPanelVolumePropertyChanged();
  void onPanelLODChanged();
  void onPanelEngineChanged();
  void step(); // the timer: one logic Step(), progress and errors

protected:
  QScopedPointer<qSlicerLAOModuleWidgetPrivate> d_ptr;
  void setup() override;

private:
  Q_DECLARE_PRIVATE(qSlicerLAOModuleWidget)
  Q_DISABLE_COPY(qSlicerLAOModuleWidget)
};

#endif
