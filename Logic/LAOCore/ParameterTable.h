#pragma once
// The one declaration of every setting a user can change (lao::Settings: the LAO parameters, multiresolution,
// engine, slice subdivision, rendering): its saved name (MRML attribute, JSON path), where it lives, its
// kind, accepted range, unit, one-line help, the CLI option that sets it (`lao` and `lao-viewer`), the widget
// the panels show it with and what the pipeline redoes when it changes. Settings' and LAOParameters'
// validate(), toAttributes(), fromAttributes() and operator==, the "lao" and "settings" sections of preset
// files (Logic/LAOIO/Presets.cxx), the CLI options with their checks and help (Applications/Common), the MRML
// node's attributes and Set/GetParameter, the panel's rows and the pipeline's invalidation are loops over
// parameterFields(): a row added here is saved, loaded, compared, checked, shown and documented everywhere.
#include "LAOCore/Settings.h"

#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace lao {

// An interval with open or closed ends; an unbounded end is +-infinity (always shown open).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool loOpen = false;
  bool hiOpen = false;
  bool contains(double v) const; // false for NaN
  std::string text() const;      // "[0.01, 4]", "(0, 100]", "[1e-09, inf)"
};

// Where a field lives: a function returning a reference into the parameters (capture-less lambdas), one
// alternative per kind. Enums go through their index so one codec serves every enum.
template <typename T> using FieldRef = T& (*)(Settings&);
struct EnumRef {
  int (*get)(const Settings&);
  void (*set)(Settings&, int);
  const char* const* names; // saved names, indexed by the enum's value
  int count;
};
using FieldSlot =
    std::variant<FieldRef<double>, FieldRef<int>, FieldRef<bool>, EnumRef, FieldRef<glm::dvec3>,
                 FieldRef<ScalarFunction>, FieldRef<ColorFunction>, FieldRef<std::vector<ClipPlane>>>;
enum class FieldKind { Double, Int, Bool, Enum, Vec3, ScalarTF, ColorTF, ClipPlanes }; // FieldSlot's order

// What a change redoes, in increasing order (Pipeline.h): nothing but the next frame; the light of the points
// the change can reach (a region update; a full LAO restart on a pass that cannot); the LAO pass from zero
// directions; the LOD selection and packing, then LAO; the engine (its GL objects), then LOD and LAO; the
// volume itself (the front end re-reads or re-converts the CT: slice subdivision), then everything.
enum class Invalidation { Render, Region, LAO, LOD, Engine, Data };
const char* toString(Invalidation level);

// The part of lao::Settings a row belongs to: its JSON section ("lao" or "settings") and the LAO-only loops
// (LAOParameters::validate...) take the LAO rows.
enum class FieldGroup { LAO, LOD, Engine, Input, Render };

// How a panel shows the row: a spin box (step, decimals), a combo box (Enum), a check box (Bool), a TF
// editor, or a composite the panel lays out itself (the ray set, the light direction, the clip planes).
enum class WidgetKind { Spin, Combo, Check, Editor, Composite };
struct WidgetHint {
  WidgetKind kind = WidgetKind::Spin;
  const char* label = ""; // the panel's row label: "Radius"
  double step = 1.0;      // Spin: one arrow step
  int decimals = 0;       // Spin: digits after the point
};

// The front ends that offer a row (a bit each). All by default; the projection is the CLI's (the viewer's and
// Slicer's 3D views have their own camera), the render step the CLI's and the viewer's (Slicer's volume
// rendering quality sets its sample distance). ParaView's LAO Light filter takes the LAO rows it is offered
// (its properties are generated from them; the others are its executive's and representation's business).
enum FrontEnd : unsigned { kCLI = 1, kViewer = 2, kSlicer = 4, kParaView = 8, kAllFrontEnds = 15 };

// A value outside the range that a row also accepts, shown and parsed by its name (QSpinBox's special
// value): sliceSubdivision 0 = "auto", lightLOD -1 = "off".
struct SpecialValue {
  const char* name = nullptr;
  double value = 0.0;
};

struct ParameterField {
  const char* key;  // attribute name (vtkMRMLLAOParametersNode, toAttributes) and the name errors use
  const char* json; // path inside its preset section ("lao" or "settings"), '.' between levels
  FieldSlot slot;
  // Double, Int: the value; ScalarTF, ColorTF: every point's value (colors: each component); Vec3: the
  // length; ClipPlanes: each normal's length; Enum: its names; Bool: none (see rule).
  Range range;
  const char* unit;          // "mm" or ""
  const char* help;          // one line, for the CLI's --help and the docs
  const char* cli = nullptr; // the `lao` option that sets it ("--radius"), or nullptr
  // Upper end also at most hiScale x the (double) field hiField: offset < radius.
  const char* hiField = nullptr;
  double hiScale = 1.0;
  // A condition tying the field to others: what is expected when it fails, nullptr when it holds.
  const char* (*rule)(const Settings&) = nullptr;
  FieldGroup group = FieldGroup::LAO;
  Invalidation invalidates = Invalidation::LAO;
  WidgetHint widget;
  SpecialValue special;
  unsigned frontEnds = kAllFrontEnds;
  // A Bool row's CLI option is a flag: "--no-jitter" sets false, "--jitter" true.

  FieldKind kind() const { return static_cast<FieldKind>(slot.index()); }
  bool isLAO() const { return group == FieldGroup::LAO; }
  bool isSpecial(double v) const { return special.name && v == special.value; }
  bool offeredBy(FrontEnd fe) const { return (frontEnds & fe) != 0; }
};

// In declaration order (validation order: ranges first, then rules): the LAO rows, then the others.
const std::deque<ParameterField>& parameterFields();              // a deque: rows keep their address
const ParameterField& parameterField(const std::string& key);     // throws lao::Error for an unknown key
const ParameterField* findParameterField(const std::string& key); // nullptr for an unknown key
// Adds a row at the end (tests: a setting added in one place reaches every front end). Not thread-safe:
// before any front end reads the table.
void addParameterField(const ParameterField& f);
void removeParameterField(const std::string& key); // a row addParameterField() added (the last)

// Typed access; T must match the field's kind (std::bad_variant_access otherwise).
template <typename T> T& fieldValue(const ParameterField& f, Settings& s) {
  return std::get<FieldRef<T>>(f.slot)(s);
}
template <typename T> const T& fieldValue(const ParameterField& f, const Settings& s) {
  return std::get<FieldRef<T>>(f.slot)(const_cast<Settings&>(s)); // the accessors only take a reference
}
// The row's value as a double (Double, Int, Bool, Enum index); Spin, Combo and Check widgets use it.
double numericValue(const ParameterField& f, const Settings& s);
void setNumericValue(const ParameterField& f, Settings& s, double v); // Int: rounded; Bool: != 0

// Enum fields: the saved name of the current value, parsing a name ("rayFamily 'cube': expected one of
// ..." otherwise) and the choices as text ("cropped or context").
std::string enumName(const ParameterField& f, const Settings& s);
int enumIndex(const ParameterField& f, const std::string& name); // -1 when not a name of f
void setEnumName(const ParameterField& f, Settings& s, const std::string& name);
std::string enumChoices(const ParameterField& f);

// The range that applies to p (hiField resolved) and its description for help ("[0, 0.999 x radius]").
Range fieldRange(const ParameterField& f, const Settings& s);
std::string rangeText(const ParameterField& f);
std::string fieldLabel(const ParameterField& f, int element = -1); // "radius (mm)", "clipPlanes[1] (mm)"

// Why p's value of f is refused: the element (clip plane, for list fields; -1 otherwise), the value as text
// and what is expected. Transfer functions are checked point by point in validateField() instead.
struct FieldProblem {
  int element = -1;
  std::string value;
  std::string expected;
};
std::optional<FieldProblem> rangeProblem(const ParameterField& f, const Settings& s);
std::optional<FieldProblem> ruleProblem(const ParameterField& f, const Settings& s);
// Throws lao::Error "LAOParameters <label> = <value>, expected <range>" ("Settings ..." for the other rows);
// TFs: their own point checks.
void validateRange(const ParameterField& f, const Settings& s);
void validateRule(const ParameterField& f, const Settings& s);

// Attribute text (the MRML form: numbers that read back exactly, TFs in Slicer's counted form).
std::string formatField(const ParameterField& f, const Settings& s);
void parseField(const ParameterField& f, Settings& s, const std::string& text); // names the field
bool fieldEquals(const ParameterField& f, const Settings& a, const Settings& b);
// The LAO rows on a bare LAOParameters (a copy inside Settings; the TFs are small).
std::string formatField(const ParameterField& f, const LAOParameters& p);
void parseField(const ParameterField& f, LAOParameters& p, const std::string& text);
std::optional<FieldProblem> rangeProblem(const ParameterField& f, const LAOParameters& p);
Range fieldRange(const ParameterField& f, const LAOParameters& p);

// The help line of a row: its help, range (or choices), special value and default ("; [0.001, 10000] mm
// (default 10)"); the CLI's --help and the panel's tooltips.
std::string fieldHelp(const ParameterField& f);
// The owning type's name in messages: "LAOParameters" or "Settings".
const char* ownerName(const ParameterField& f);

// std::visit helper for FieldSlot: Overloaded{[](FieldRef<double> r) {...}, ...}.
template <class... Ts> struct Overloaded : Ts... { using Ts::operator()...; };
template <class... Ts> Overloaded(Ts...) -> Overloaded<Ts...>;

} // namespace lao
