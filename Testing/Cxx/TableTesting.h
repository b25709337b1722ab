#pragma once
// Values the table-driven tests of every front end move a row of the field table to (ParameterTable.h):
// another value inside its range, and the values just outside each end, chosen from the row alone.
#include "LAOCore/ParameterTable.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace lao::test {

// s with the single-value row f at another value inside its range (enums: the next name; bools: the
// other; numbers: the next integer or a point between the ends, at most 1 when unbounded above).
inline Settings withOtherValue(const ParameterField& f, Settings s) {
  const double v = numericValue(f, s);
  const Range r = fieldRange(f, s);
  if (f.kind() == FieldKind::Enum)
    setNumericValue(f, s, (static_cast<int>(v) + 1) % std::get<EnumRef>(f.slot).count);
  else if (f.kind() == FieldKind::Bool)
    setNumericValue(f, s, v == 0.0);
  else if (f.kind() == FieldKind::Int)
    setNumericValue(f, s, v + 1 <= r.hi && !f.isSpecial(v + 1) ? v + 1 : std::max(r.lo, v - 1));
  else {
    const double hi = std::isfinite(r.hi) ? r.hi : std::max(r.lo, 0.0) + 1.0;
    const double mid = 0.5 * (r.lo + std::min(hi, std::max(r.lo, 0.0) + 1.0));
    setNumericValue(f, s, mid != v ? mid : 0.5 * (mid + hi));
  }
  return s;
}

// Just outside the lower or upper end of the row's range in s, in a text that reads back as that number
// (past the special value below the range); nothing for an unbounded end.
inline std::optional<double> justOutside(const ParameterField& f, const Settings& s, bool upper) {
  const Range r = fieldRange(f, s);
  const double end = upper ? r.hi : r.lo, sign = upper ? 1.0 : -1.0;
  if (!std::isfinite(end)) return std::nullopt;
  if (upper ? r.hiOpen : r.loOpen) return end;
  double v = f.kind() == FieldKind::Int ? end + sign : end + sign * std::max(1.0, std::abs(end)) * 1e-9;
  if (f.isSpecial(v)) v += sign;
  return v;
}

} // namespace lao::test
