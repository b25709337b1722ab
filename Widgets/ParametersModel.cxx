#include "ParametersModel.h"

#include "Error.h"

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

QString ParametersModel::problem(const LAOParameters& p) {
  try {
    p.validate();
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

// The rules of Pipeline::setLOD / setEngine, so that what the model emits the pipeline accepts.
QString ParametersModel::problem(const LODOptions& lod, Engine e) {
  try {
    lod.settings.validate();
  } catch (const std::exception& ex) {
    return QString::fromStdString(ex.what());
  }
  if (lod.light.on() && lod.mode != LODMode::Auto)
    return tr("light LOD needs auto LOD: it interpolates light inside packed 16^3 blocks");
  if (lod.light.on() && e == Engine::GL)
    return tr("light LOD runs on the CPU engine only: use engine cpu or auto, or switch light LOD off");
  return {};
}

void ParametersModel::setVolumeProperty(const VolumeProperty& vp) {
  vp.validate();
  vp_ = vp;
}

void ParametersModel::setParameters(const LAOParameters& p) {
  p.validate();
  lao_ = p;
}

void ParametersModel::setLOD(const LODOptions& lod) {
  const QString why = problem(lod, engine_);
  if (!why.isEmpty()) throw Error(why.toStdString());
  lod_ = lod;
}

void ParametersModel::setEngine(Engine e) {
  const QString why = problem(lod_, e);
  if (!why.isEmpty()) throw Error(why.toStdString());
  engine_ = e;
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

bool ParametersModel::editParameters(const LAOParameters& p) {
  const QString why = problem(p);
  if (!why.isEmpty()) return reject(why);
  lastError_.clear();
  if (p == lao_) return true;
  lao_ = p;
  emit parametersChanged();
  return true;
}

bool ParametersModel::editLOD(const LODOptions& lod) {
  const QString why = problem(lod, engine_);
  if (!why.isEmpty()) return reject(why);
  lastError_.clear();
  if (lod == lod_) return true;
  lod_ = lod;
  emit lodChanged();
  return true;
}

bool ParametersModel::editEngine(Engine e) {
  const QString why = problem(lod_, e);
  if (!why.isEmpty()) return reject(why);
  lastError_.clear();
  if (e == engine_) return true;
  engine_ = e;
  emit engineChanged();
  return true;
}

} // namespace lao::widgets
