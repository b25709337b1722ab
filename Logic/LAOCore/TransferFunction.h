#pragma once
// Transfer functions over HU, and their string form. The string form is 3D Slicer's
// vtkMRMLVolumePropertyNode format: the first number is the count of doubles that follow, then x,y pairs
// (scalar opacity) or x,r,g,b quadruples (color), so presets move between Slicer and LAO unchanged.
#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace lao {

struct ScalarPoint {
  double x = 0.0;
  double y = 0.0;
  bool operator==(const ScalarPoint& o) const { return x == o.x && y == o.y; }
};
struct ColorPoint {
  double x = 0.0;
  glm::dvec3 rgb{0.0};
  bool operator==(const ColorPoint& o) const { return x == o.x && rgb == o.rgb; }
};

// Piecewise-linear scalar function; constant beyond the end points (as vtkPiecewiseFunction with clamping).
struct ScalarFunction {
  std::vector<ScalarPoint> points; // sorted by x (validate() checks)
  double evaluate(double x) const;
  void validate(const char* what, double lo, double hi) const; // y in [lo, hi], x non-decreasing
  bool operator==(const ScalarFunction& o) const { return points == o.points; }
};

// Piecewise-linear RGB function; constant beyond the end points (as vtkColorTransferFunction, clamping on).
struct ColorFunction {
  std::vector<ColorPoint> points;
  glm::dvec3 evaluate(double x) const;
  void validate(const char* what) const; // rgb in [0,1], x non-decreasing
  bool operator==(const ColorFunction& o) const { return points == o.points; }
};

// Parsing throws lao::Error naming `what`, the offending token and the expected form.
ScalarFunction parseScalarFunction(const std::string& s, const char* what);
ColorFunction parseColorFunction(const std::string& s, const char* what);
std::string formatScalarFunction(const ScalarFunction& f);
std::string formatColorFunction(const ColorFunction& f);

// Numbers in attribute strings: shortest text that reads back to the same double.
std::string formatDouble(double v);
double parseDouble(const std::string& s, const char* what);
std::vector<double> parseDoubles(const std::string& s, const char* what);

// A table sampled once per TF change at integer HU from `lo` to `hi` (inclusive) and read with linear
// interpolation, so any trilinearly interpolated HU maps to a value without re-evaluating the TF.
template <typename T> struct LookupTable {
  int lo = 0;
  std::vector<T> values;
  T lookup(float hu) const {
    float t = hu - static_cast<float>(lo);
    const float last = static_cast<float>(values.size() - 1);
    t = t < 0.0f ? 0.0f : (t > last ? last : t);
    const int i = static_cast<int>(t);
    const int j = i + 1 < static_cast<int>(values.size()) ? i + 1 : i;
    const float f = t - static_cast<float>(i);
    return values[i] * (1.0f - f) + values[j] * f;
  }
};

} // namespace lao
