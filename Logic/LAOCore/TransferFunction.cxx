#include "LAOCore/TransferFunction.h"

#include "LAOCore/Error.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace lao {

namespace {
template <typename P, typename V, typename Get>
V piecewise(const std::vector<P>& pts, double x, V empty, Get get) {
  if (pts.empty()) return empty;
  if (x <= pts.front().x) return get(pts.front());
  if (x >= pts.back().x) return get(pts.back());
  // Binary search for the segment containing x.
  std::size_t lo = 0, hi = pts.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (pts[mid].x <= x ? lo : hi) = mid;
  }
  const double w = pts[hi].x - pts[lo].x;
  const double t = w > 0.0 ? (x - pts[lo].x) / w : 1.0;
  return get(pts[lo]) * (1.0 - t) + get(pts[hi]) * t;
}
} // namespace

double ScalarFunction::evaluate(double x) const {
  return piecewise(points, x, 0.0, [](const ScalarPoint& p) { return p.y; });
}

glm::dvec3 ColorFunction::evaluate(double x) const {
  return piecewise(points, x, glm::dvec3(0.0), [](const ColorPoint& p) { return p.rgb; });
}

void ScalarFunction::validate(const char* what, double lo, double hi) const {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ScalarPoint& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw Error(cat(what, ": point ", i, " is not finite (", p.x, ", ", p.y, ")"));
    if (p.y < lo || p.y > hi)
      throw Error(
          cat(what, ": point ", i, " at x=", p.x, " has value ", p.y, ", expected [", lo, ", ", hi, "]"));
    if (i > 0 && p.x < points[i - 1].x)
      throw Error(cat(what, ": point ", i, " x=", p.x, " is below the previous x=", points[i - 1].x,
                      ", expected non-decreasing x"));
  }
}

void ColorFunction::validate(const char* what) const {
  for (std::size_t i = 0; i < points.size(); ++i) {
    const ColorPoint& p = points[i];
    for (int c = 0; c < 3; ++c)
      if (!(p.rgb[c] >= 0.0 && p.rgb[c] <= 1.0))
        throw Error(
            cat(what, ": point ", i, " at x=", p.x, " has color component ", p.rgb[c], ", expected [0, 1]"));
    if (!std::isfinite(p.x)) throw Error(cat(what, ": point ", i, " x is not finite"));
    if (i > 0 && p.x < points[i - 1].x)
      throw Error(cat(what, ": point ", i, " x=", p.x, " is below the previous x=", points[i - 1].x,
                      ", expected non-decreasing x"));
  }
}

std::string formatDouble(double v) {
  char buf[32];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

double parseDouble(const std::string& s, const char* what) {
  const char* b = s.c_str();
  while (*b == ' ' || *b == '\t') ++b;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(b, &end);
  while (end && (*end == ' ' || *end == '\t')) ++end;
  if (end == b || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw Error(cat(what, ": '", s, "' is not a finite number"));
  return v;
}

std::vector<double> parseDoubles(const std::string& s, const char* what) {
  std::istringstream in(s);
  std::vector<double> out;
  std::string tok;
  while (in >> tok) out.push_back(parseDouble(tok, what));
  return out;
}

namespace {
// Slicer's form: "<count> v1 v2 ... v_count"; count must be a multiple of `stride`.
std::vector<double> parseCounted(const std::string& s, const char* what, int stride) {
  const std::vector<double> v = parseDoubles(s, what);
  if (v.empty()) throw Error(cat(what, ": empty string, expected '<count> values...'"));
  const double n = v[0];
  if (n < 0 || n != std::floor(n) || static_cast<std::size_t>(n) % stride != 0)
    throw Error(cat(what, ": count ", n, " is not a non-negative multiple of ", stride));
  if (static_cast<std::size_t>(n) != v.size() - 1)
    throw Error(cat(what, ": count says ", n, " values but ", v.size() - 1, " follow"));
  return std::vector<double>(v.begin() + 1, v.end());
}
} // namespace

ScalarFunction parseScalarFunction(const std::string& s, const char* what) {
  const std::vector<double> v = parseCounted(s, what, 2);
  ScalarFunction f;
  for (std::size_t i = 0; i < v.size(); i += 2) f.points.push_back({v[i], v[i + 1]});
  f.validate(what, -1e300, 1e300);
  return f;
}

ColorFunction parseColorFunction(const std::string& s, const char* what) {
  const std::vector<double> v = parseCounted(s, what, 4);
  ColorFunction f;
  for (std::size_t i = 0; i < v.size(); i += 4) f.points.push_back({v[i], {v[i + 1], v[i + 2], v[i + 3]}});
  f.validate(what);
  return f;
}

std::string formatScalarFunction(const ScalarFunction& f) {
  std::string s = std::to_string(f.points.size() * 2);
  for (const ScalarPoint& p : f.points) s += " " + formatDouble(p.x) + " " + formatDouble(p.y);
  return s;
}

std::string formatColorFunction(const ColorFunction& f) {
  std::string s = std::to_string(f.points.size() * 4);
  for (const ColorPoint& p : f.points)
    s += " " + formatDouble(p.x) + " " + formatDouble(p.rgb.r) + " " + formatDouble(p.rgb.g) + " " +
         formatDouble(p.rgb.b);
  return s;
}

} // namespace lao
