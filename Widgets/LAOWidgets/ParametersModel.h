#pragma once
// lao::widgets::ParametersModel: what the LAO panel edits, in lao's own types — the main TF
// (VolumeProperty) and every row of the field table (lao::Settings: the LAO parameters, multiresolution,
// engine, slice subdivision, rendering). The panel is a view of it; the owner (the viewer, the Slicer module
// widget) listens to its signals and forwards the values to lao::Pipeline or the MRML node.
//
// Two kinds of writes:
//  - set*(): the owner. Stores the value and emits nothing (the owner knows what it set); call
//    LAOPanel::refresh() after. Values are validated like Pipeline's setters (throws lao::Error).
//  - edit*(): a user change from the panel. The value is validated first (the table's ranges and rules:
//    Settings::validate, VolumeProperty::validate); a valid value that differs from the stored one is
//    stored and one signal emitted per part that changed (parametersChanged for the LAO rows, lodChanged,
//    engineChanged, settingsChanged for the others). An invalid one is refused: nothing is stored,
//    editRejected(message) says why, and edit*() returns false.
#include "LAOCore/Settings.h"
#include "LAOCore/VolumeProperty.h"

#include <QObject>
#include <QString>

namespace lao::widgets {

class ParametersModel : public QObject {
  Q_OBJECT
public:
  explicit ParametersModel(QObject* parent = nullptr);

  // ---- the owner: no signals ----
  void setVolumeProperty(const VolumeProperty& vp);
  void setParameters(const LAOParameters& p);
  void setLOD(const LODOptions& lod);
  void setEngine(Engine e);
  void setSettings(const Settings& s);

  const VolumeProperty& volumeProperty() const { return vp_; }
  const LAOParameters& parameters() const { return settings_.lao; }
  LODOptions lod() const { return settings_.lod(); }
  Engine engine() const { return settings_.engine; }
  const Settings& settings() const { return settings_; }

  // ---- user edits (the panel): validated, then one signal per part changed ----
  bool editVolumeProperty(const VolumeProperty& vp);
  bool editParameters(const LAOParameters& p);
  bool editLOD(const LODOptions& lod);
  bool editEngine(Engine e);
  bool editSettings(const Settings& s);
  QString lastError() const { return lastError_; }

  // Why a value is refused ("" when valid), without storing anything.
  static QString problem(const VolumeProperty& vp);
  static QString problem(const Settings& s);

signals:
  void volumePropertyChanged();
  void parametersChanged();
  void lodChanged();
  void engineChanged();
  void settingsChanged(); // rows other than LAO, LOD and engine: slice subdivision, rendering
  void editRejected(const QString& message);

private:
  bool reject(const QString& message);
  VolumeProperty vp_;
  Settings settings_;
  QString lastError_;
};

} // namespace lao::widgets
