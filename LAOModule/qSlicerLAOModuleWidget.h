#ifndef __qSlicerLAOModuleWidget_h
#define __qSlicerLAOModuleWidget_h
// Module panel: input volume and parameters node selectors, a preset selector, the Widgets/ TF editors and
// LAO controls (lao::widgets::LAOPanel, its sections folded in ctkCollapsibleButtons) bound to the
// parameters node and the main volume property node, progress, and "show with LAO". The nodes are the only
// state: panel edits go to them (one write per committed edit), node changes redraw the panel.
//
// Picking a volume is all LAO needs: a parameters node is made if none is selected, and the volume's
// volume rendering property (or the chosen preset's TF) becomes the main TF (vtkSlicerLAOLogic::
// SetInputVolume). LAO runs on the logic's worker thread; a timer on the main thread only forwards scene
// changes and swaps in published light (vtkSlicerLAOLogic::Step(0)) while the light is incomplete.

#include "qSlicerLAOModuleExport.h"

// Slicer includes
#include <qSlicerAbstractModuleWidget.h>

class qSlicerLAOModuleWidgetPrivate;
class vtkMRMLNode;
namespace lao::widgets {
class LAOPanel;
}

class Q_SLICER_QTMODULES_LAO_EXPORT qSlicerLAOModuleWidget : public qSlicerAbstractModuleWidget {
  Q_OBJECT

public:
  typedef qSlicerAbstractModuleWidget Superclass;
  explicit qSlicerLAOModuleWidget(QWidget* parent = nullptr);
  ~qSlicerLAOModuleWidget() override;

  /// The TF editors and LAO controls (tests drive them as a user does).
  lao::widgets::LAOPanel* panel() const;

public slots:
  /// Accepts only vtkMRMLLAOParametersNode (or null); makes it the logic's active node.
  void setParameterNode(vtkMRMLNode* node);
  void updateWidgetFromMRML();
  void applyPreset(const QString& name);
  void setShowInThreeDViews(bool show);

protected slots:
  void onVolumeNodeChanged(vtkMRMLNode* node);
  void onPanelSettingsChanged();
  void onPanelVolumePropertyChanged();
  void onSceneEndClose();
  void step(); // the timer: forwards changes, shows published light, progress and errors

protected:
  QScopedPointer<qSlicerLAOModuleWidgetPrivate> d_ptr;
  void setup() override;
  void setMRMLScene(vtkMRMLScene* scene) override;

private:
  Q_DECLARE_PRIVATE(qSlicerLAOModuleWidget)
  Q_DISABLE_COPY(qSlicerLAOModuleWidget)
};

#endif
