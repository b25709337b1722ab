#pragma once
// lao::widgets::LAOPanel: every LAO control in one panel, a view of a ParametersModel (the standalone
// viewer's side panel, and the body of the Slicer module panel):
//  - main TF (colour + opacity), emission TF (colour + strength, enable, gain), absorption TF (opacity used
//    only by the LAO pass, enable, "Same as main" copying the main opacity as a start);
//  - LAO: radius (mm), ray set (family, level, the ray count), offset (mm), directional weighting (bias and
//    direction), clip mode;
//  - multiresolution (full / auto, budget in MB, the reduction the owner reports via setLODInfo);
//  - engine (auto / cpu / gl, the reason the owner reports via setEngineInfo).
// Every user edit goes to the model's edit*() (validated, one signal per change); a refused edit puts the
// control back to the model's value and shows the reason under the panel. After the owner changes the model
// with its set*() calls, refresh() shows the new values (emitting nothing).
//
// Sections (main TF, emission, absorption, LAO, multiresolution, engine) are made by a SectionMaker: titled
// group boxes by default (the viewer); the 3D Slicer module folds them in ctkCollapsibleButtons, as
// Slicer's modules do.
#include <QString>
#include <QWidget>

#include <functional>
#include <vector>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace lao::widgets {

class ParametersModel;
class TransferFunctionEditor;

class LAOPanel : public QWidget {
  Q_OBJECT
public:
  // Returns the section widget holding `body` under `title`, open or folded at first.
  using SectionMaker = std::function<QWidget*(const QString& title, QWidget* body, bool expanded)>;
  explicit LAOPanel(ParametersModel* model, QWidget* parent = nullptr, SectionMaker sections = {});
  ~LAOPanel() override;
  ParametersModel* model() const { return model_; }

  void refresh();                      // every control from the model; emits nothing
  void setRange(double lo, double hi); // HU range of the data: the x axis of the three editors
  void setHistogram(const std::vector<double>& counts, double lo, double hi);
  void setLODInfo(const QString& text);
  void setEngineInfo(const QString& text);
  QString status() const; // the last refused edit's reason ("" after an accepted one)

  TransferFunctionEditor* mainEditor() const { return main_; }
  TransferFunctionEditor* emissionEditor() const { return emission_; }
  TransferFunctionEditor* absorptionEditor() const { return absorption_; }
  // The controls (also found by objectName, the name in parentheses).
  QCheckBox* emissionEnabled() const { return emissionOn_; }     // (emissionEnabled)
  QDoubleSpinBox* emissionGain() const { return gain_; }         // (emissionGain)
  QCheckBox* absorptionEnabled() const { return absorptionOn_; } // (absorptionEnabled)
  QPushButton* sameAsMainButton() const { return sameAsMain_; }  // (absorptionSameAsMain)
  QDoubleSpinBox* radiusBox() const { return radius_; }          // (radius)
  QDoubleSpinBox* offsetBox() const { return offset_; }          // (offset)
  QComboBox* rayFamilyBox() const { return family_; }            // (rayFamily)
  QSpinBox* rayLevelBox() const { return level_; }               // (subdivision)
  QLabel* rayCountLabel() const { return rayCount_; }            // (rayCount)
  QDoubleSpinBox* weightBiasBox() const { return bias_; }        // (weightBias)
  QComboBox* weightDirectionBox() const { return direction_; }   // (weightDirection)
  QComboBox* clipModeBox() const { return clipMode_; }           // (clipMode)
  QComboBox* lodModeBox() const { return lodMode_; }             // (lodMode)
  QSpinBox* budgetBox() const { return budget_; }                // (lodBudget)
  QLabel* lodInfoLabel() const { return lodInfo_; }              // (lodInfo)
  QComboBox* engineBox() const { return engine_; }               // (engine)
  QLabel* engineInfoLabel() const { return engineInfo_; }        // (engineInfo)

private:
  QWidget* buildTransferFunctions();
  QWidget* buildLAOControls();
  QWidget* buildLODAndEngine();
  void connectTransferFunctions();
  void connectLAOControls();
  void connectLODAndEngine();
  void refreshTransferFunctions();
  void refreshLAOControls();
  void refreshLODAndEngine();
  void showStatus(bool accepted);
  QWidget* section(const QString& title, QWidget* body, bool expanded) const;

  ParametersModel* model_;
  SectionMaker sections_;
  bool refreshing_ = false;
  TransferFunctionEditor* main_ = nullptr;
  TransferFunctionEditor* emission_ = nullptr;
  TransferFunctionEditor* absorption_ = nullptr;
  QCheckBox* emissionOn_ = nullptr;
  QDoubleSpinBox* gain_ = nullptr;
  QCheckBox* absorptionOn_ = nullptr;
  QPushButton* sameAsMain_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QDoubleSpinBox* offset_ = nullptr;
  QComboBox* family_ = nullptr;
  QSpinBox* level_ = nullptr;
  QLabel* rayCount_ = nullptr;
  QDoubleSpinBox* bias_ = nullptr;
  QComboBox* direction_ = nullptr;
  QComboBox* clipMode_ = nullptr;
  QComboBox* lodMode_ = nullptr;
  QSpinBox* budget_ = nullptr;
  QLabel* lodInfo_ = nullptr;
  QComboBox* engine_ = nullptr;
  QLabel* engineInfo_ = nullptr;
  QLabel* status_ = nullptr;
};

} // namespace lao::widgets
