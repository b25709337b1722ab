#ifndef __qSlicerLAOModule_h
#define __qSlicerLAOModule_h
// The Slicer loadable module: creates vtkSlicerLAOLogic and qSlicerLAOModuleWidget (Slicer mode only).

#include "qSlicerLAOModuleExport.h"

// Slicer includes
#include <qSlicerLoadableModule.h>

class Q_SLICER_QTMODULES_LAO_EXPORT qSlicerLAOModule : public qSlicerLoadableModule {
  Q_OBJECT
  Q_PLUGIN_METADATA(IID "org.slicer.modules.loadable.qSlicerLoadableModule/1.0")
  Q_INTERFACES(qSlicerLoadableModule)

public:
  typedef qSlicerLoadableModule Superclass;
  explicit qSlicerLAOModule(QObject* parent = nullptr);
  ~qSlicerLAOModule() override;

  qSlicerGetTitleMacro(tr("Local Ambient Occlusion"));

  QString helpText() const override;
  QString acknowledgementText() const override;
  QStringList contributors() const override;
  QStringList categories() const override;
  QStringList dependencies() const override;
  QIcon icon() const override; // Resources/Icons/LAO.png

protected:
  void setup() override;
  qSlicerAbstractModuleRepresentation* createWidgetRepresentation() override;
  vtkMRMLAbstractLogic* createLogic() override;

private:
  Q_DISABLE_COPY(qSlicerLAOModule)
};

#endif
