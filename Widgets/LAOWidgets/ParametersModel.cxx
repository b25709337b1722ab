#include "LAOWidgets/ParametersModel.h"

#include "LAOCore/Error.h"
#include "LAOCore/ParameterTable.h"

namespace lao::widgets {

ParametersModel::ParametersModel(QObject* parent) : QObject(parent) {}

QString ParametersModel::problem(const VolumeProperty& vp) {
  try {
    vp.validate();
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

// The table's ranges and rules (the light-LOD combination rules of Pipeline::setLOD and setEngine among
// them), so that what the model emits the pipeline and the MRML node accept.
QString ParametersModel::problem(const Settings& s) {
  try {
    s.validate();
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

void ParametersModel::setVolumeProperty(const VolumeProperty& vp) {
  vp.validate();
  vp_ = vp;
}

void ParametersModel::setSettings(const Settings& s) {
  s.validate();
  settings_ = s;
}

void ParametersModel::setParameters(const LAOParameters& p) {
  Settings s = settings_;
  s.lao = p;
  setSettings(s);
}

void ParametersModel::setLOD(const LODOptions& lod) {
  Settings s = settings_;
  s.setLOD(lod);
  setSettings(s);
}

void ParametersModel::setEngine(Engine e) {
  Settings s = settings_;
  s.engine = e;
  setSettings(s);
}

bool ParametersModel::reject(const QString& message) {
  lastError_ = message;
  emit editRejected(message);
  return false;
}

bool ParametersModel::editVolumeProperty(const VolumeProperty& vp) {
  const QString why = problem(vp);
  if (!why.isEmpty()) return reject(why);
  lastError_.clear();
  if (vp == vp_) return true;
  vp_ = vp;
  emit volumePropertyChanged();
  return true;
}

bool ParametersModel::editSettings(const Settings& s) {
  const QString why = problem(s);
  if (!why.isEmpty()) return reject(why);
  lastError_.clear();
  bool lao = false, lod = false, engine = false, other = false;
  for (const ParameterField& f : parameterFields()) {
    if (fieldEquals(f, s, settings_)) continue;
    lao |= f.isLAO();
    lod |= f.group == FieldGroup::LOD;
    engine |= f.group == FieldGroup::Engine;
    other |= f.group == FieldGroup::Input || f.group == FieldGroup::Render;
  }
  settings_ = s;
  if (lao) emit parametersChanged();
  if (lod) emit lodChanged();
  if (engine) emit engineChanged();
  if (other) emit settingsChanged();
  return true;
}

bool ParametersModel::editParameters(const LAOParameters& p) {
  Settings s = settings_;
  s.lao = p;
  return editSettings(s);
}

bool ParametersModel::editLOD(const LODOptions& lod) {
  Settings s = settings_;
  s.setLOD(lod);
  return editSettings(s);
}

bool ParametersModel::editEngine(Engine e) {
  Settings s = settings_;
  s.engine = e;
  return editSettings(s);
}

} // namespace lao::widgets
