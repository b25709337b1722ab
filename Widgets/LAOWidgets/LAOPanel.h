#pragma once
// lao::widgets::LAOPanel: every LAO control in one panel, a view of a ParametersModel (the standalone
// viewer's side panel, and the body of the Slicer module panel):
//  - main TF (colour + opacity), emission TF (colour + strength, enable, gain), absorption TF (opacity used
//    only by the LAO pass, enable, "Same as main" copying the main opacity as a start);
//  - LAO: radius (mm), ray set (family, level, the ray count), offset (mm), directional weighting (bias and
//    direction), clip mode;
//  - multiresolution (full / auto, budget in MB, light LOD, the reduction the owner reports via setLODInfo);
//  - engine (auto / cpu / gl, the reason the owner reports via setEngineInfo);
//  - rendering (shading, exposure, light read, jitter...) and slice subdivision.
// The controls of single settings are made from the field table (ParameterTable.h): the widget kind, range,
// step, decimals, unit, tooltip and special value of each row, its key as objectName; a row added there
// appears here with no change (fieldControl()).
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
class QFormLayout;

namespace lao {
struct ParameterField;
}

namespace lao::widgets {

class ParametersModel;
class TransferFunctionEditor;

class LAOPanel : public QWidget {
  Q_OBJECT
public:
  // Returns the section widget holding `body` under `title`, open or folded at first.
  using SectionMaker = std::function<QWidget*(const QString& title, QWidget* body, bool expanded)>;
  // frontEnd: the lao::FrontEnd bit whose rows of the field table the panel shows (the viewer's by default).
  explicit LAOPanel(ParametersModel* model, QWidget* parent = nullptr, SectionMaker sections = {},
                    unsigned frontEnd = 2 /* lao::kViewer */);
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
  QComboBox* lodModeBox() const { return lodMode_; }             // (multiresolution)
  QDoubleSpinBox* budgetBox() const { return budget_; }          // (multiresolutionBudgetMB)
  QLabel* lodInfoLabel() const { return lodInfo_; }              // (lodInfo)
  QComboBox* engineBox() const { return engine_; }               // (engine)
  QLabel* engineInfoLabel() const { return engineInfo_; }        // (engineInfo)
  // The control of any row of the field table by its key (a QSpinBox, QDoubleSpinBox, QComboBox or
  // QCheckBox; nullptr for the TFs and composites).
  QWidget* fieldControl(const char* key) const;

private:
  QWidget* buildTransferFunctions();
  QWidget* buildLAOControls();
  QWidget* buildLODAndEngine();
  QWidget* buildRendering();
  QWidget* makeControl(const ParameterField& f); // the row's widget, connected and registered
  void addRows(QFormLayout* form, bool (*wanted)(const ParameterField&));
  void refreshControls();
  void connectTransferFunctions();
  void connectLAOControls();
  void refreshTransferFunctions();
  void refreshLAOControls();
  void showStatus(bool accepted);
  QWidget* section(const QString& title, QWidget* body, bool expanded) const;

  ParametersModel* model_;
  SectionMaker sections_;
  unsigned frontEnd_;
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
  QDoubleSpinBox* budget_ = nullptr;
  QLabel* lodInfo_ = nullptr;
  QComboBox* engine_ = nullptr;
  QLabel* engineInfo_ = nullptr;
  QLabel* status_ = nullptr;
  struct Control {
    const ParameterField* field;
    QWidget* widget;
  };
  std::vector<Control> controls_; // every table-made control, refreshed from the model
};

} // namespace lao::widgets
