#pragma once
// The one declaration of every lao::LAOParameters field: its saved name (MRML attribute, JSON path), where it
// lives, its kind, accepted range, unit, one-line help and the `lao` CLI option that sets it. validate(),
// toAttributes(), fromAttributes() and operator== (LAOParameters.cxx), the "lao" section of preset files
// (Logic/IO/Presets.cxx) and the CLI's LAO options, their range checks and help (Applications/lao) are loops
// over parameterFields(): a field added here is saved, loaded, compared, checked and documented everywhere.
#include "LAOParameters.h"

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
template <typename T> using FieldRef = T& (*)(LAOParameters&);
struct EnumRef {
  int (*get)(const LAOParameters&);
  void (*set)(LAOParameters&, int);
  const char* const* names; // saved names, indexed by the enum's value
  int count;
};
using FieldSlot =
    std::variant<FieldRef<double>, FieldRef<int>, FieldRef<bool>, EnumRef, FieldRef<glm::dvec3>,
                 FieldRef<ScalarFunction>, FieldRef<ColorFunction>, FieldRef<std::vector<ClipPlane>>>;
enum class FieldKind { Double, Int, Bool, Enum, Vec3, ScalarTF, ColorTF, ClipPlanes }; // FieldSlot's order

struct ParameterField {
  const char* key;  // attribute name (vtkMRMLLAOParametersNode, toAttributes) and the name errors use
  const char* json; // path inside a preset's "lao" object, '.' between levels: "emission.gain"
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
  const char* (*rule)(const LAOParameters&) = nullptr;

  FieldKind kind() const { return static_cast<FieldKind>(slot.index()); }
};

// In declaration order (validation order: ranges first, then rules).
const std::vector<ParameterField>& parameterFields();
const ParameterField& parameterField(const std::string& key); // throws lao::Error for an unknown key

// Typed access; T must match the field's kind (std::bad_variant_access otherwise).
template <typename T> T& fieldValue(const ParameterField& f, LAOParameters& p) {
  return std::get<FieldRef<T>>(f.slot)(p);
}
template <typename T> const T& fieldValue(const ParameterField& f, const LAOParameters& p) {
  return std::get<FieldRef<T>>(f.slot)(const_cast<LAOParameters&>(p)); // the accessors only take a reference
}

// Enum fields: the saved name of the current value, parsing a name ("rayFamily 'cube': expected one of
// ..." otherwise) and the choices as text ("cropped or context").
std::string enumName(const ParameterField& f, const LAOParameters& p);
int enumIndex(const ParameterField& f, const std::string& name); // -1 when not a name of f
void setEnumName(const ParameterField& f, LAOParameters& p, const std::string& name);
std::string enumChoices(const ParameterField& f);

// The range that applies to p (hiField resolved) and its description for help ("[0, 0.999 x radius]").
Range fieldRange(const ParameterField& f, const LAOParameters& p);
std::string rangeText(const ParameterField& f);
std::string fieldLabel(const ParameterField& f, int element = -1); // "radius (mm)", "clipPlanes[1] (mm)"

// Why p's value of f is refused: the element (clip plane, for list fields; -1 otherwise), the value as text
// and what is expected. Transfer functions are checked point by point in validateField() instead.
struct FieldProblem {
  int element = -1;
  std::string value;
  std::string expected;
};
std::optional<FieldProblem> rangeProblem(const ParameterField& f, const LAOParameters& p);
std::optional<FieldProblem> ruleProblem(const ParameterField& f, const LAOParameters& p);
// Throws lao::Error "LAOParameters <label> = <value>, expected <range>"; TFs: their own point checks.
void validateRange(const ParameterField& f, const LAOParameters& p);
void validateRule(const ParameterField& f, const LAOParameters& p);

// Attribute text (the MRML form: numbers that read back exactly, TFs in Slicer's counted form).
std::string formatField(const ParameterField& f, const LAOParameters& p);
void parseField(const ParameterField& f, LAOParameters& p, const std::string& text); // names the field
bool fieldEquals(const ParameterField& f, const LAOParameters& a, const LAOParameters& b);

// std::visit helper for FieldSlot: Overloaded{[](FieldRef<double> r) {...}, ...}.
template <class... Ts> struct Overloaded : Ts... { using Ts::operator()...; };
template <class... Ts> Overloaded(Ts...) -> Overloaded<Ts...>;

} // namespace lao
