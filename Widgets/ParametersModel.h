#pragma once
// lao::widgets::ParametersModel: what the LAO panel edits, in lao's own types — the main TF
// (VolumeProperty), the LAO parameters (LAOParameters: radius, rays, emission, absorption, clip mode...),
// the multiresolution options (LODOptions) and the engine. The panel is a view of it; the owner (the
// viewer, the Slicer module widget) listens to its signals and forwards the values to lao::Pipeline or the
// MRML node.
//
// Two kinds of writes:
//  - set*(): the owner. Stores the value and emits nothing (the owner knows what it set); call
//    LAOPanel::refresh() after. Values are validated like Pipeline's setters (throws lao::Error).
//  - edit*(): a user change from the panel. The value is validated first (LAOParameters::validate,
//    VolumeProperty::validate, LODSettings::validate and the light-LOD combination rules of Pipeline); a
//    valid value that differs from the stored one is stored and its signal emitted once. An invalid one is
//    refused: nothing is stored, editRejected(message) says why, and edit*() returns false.
#include "LAOParameters.h"
#include "Pipeline.h"
#include "VolumeProperty.h"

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

  const VolumeProperty& volumeProperty() const { return vp_; }
  const LAOParameters& parameters() const { return lao_; }
  const LODOptions& lod() const { return lod_; }
  Engine engine() const { return engine_; }

  // ---- user edits (the panel): validated, then one signal per change ----
  bool editVolumeProperty(const VolumeProperty& vp);
  bool editParameters(const LAOParameters& p);
  bool editLOD(const LODOptions& lod);
  bool editEngine(Engine e);
  QString lastError() const { return lastError_; }

  // Why a combination is refused ("" when valid), without storing anything.
  static QString problem(const VolumeProperty& vp);
  static QString problem(const LAOParameters& p);
  static QString problem(const LODOptions& lod, Engine e);

signals:
  void volumePropertyChanged();
  void parametersChanged();
  void lodChanged();
  void engineChanged();
  void editRejected(const QString& message);

private:
  bool reject(const QString& message);
  VolumeProperty vp_;
  LAOParameters lao_;
  LODOptions lod_;
  Engine engine_ = Engine::Auto;
  QString lastError_;
};

} // namespace lao::widgets
