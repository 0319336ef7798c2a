#include "riskplan/core/physical_ranges.hpp"

#include <cmath>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {

bool PhysicalRange::contains(double value) const {
  if (!std::isfinite(value) || value > hi)
    return false;
  return lo_open ? value > lo : value >= lo;
}

std::string PhysicalRange::describe() const {
  // Appended piecewise: "(" + s + ... trips GCC 12's false -Wrestrict positive at -O3.
  std::string text(lo_open ? "(" : "[");
  text += format_exact(lo);
  text += ", ";
  text += format_exact(hi);
  text += ']';
  if (!unit.empty()) {
    text += ' ';
    text += unit;
  }
  return text;
}

void require_in_range(double value, const PhysicalRange& range, const std::string& what) {
  if (!range.contains(value)) {
    throw InputError(what + " = " + format_exact(value) + " is outside the accepted range " +
                     range.describe());
  }
}

}  // namespace riskplan
