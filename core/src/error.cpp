#include "riskplan/core/error.hpp"

#include <cmath>

#include "riskplan/core/format.hpp"

namespace riskplan {

void require_finite(double value, const std::string& what) {
  if (!std::isfinite(value)) {
    throw InputError(what + " must be finite, got " + format_exact(value));
  }
}

void require_non_negative(double value, const std::string& what) {
  require_finite(value, what);
  if (value < 0.0)
    throw InputError(what + " must be >= 0, got " + format_exact(value));
}

void require_positive(double value, const std::string& what) {
  require_finite(value, what);
  if (value <= 0.0)
    throw InputError(what + " must be > 0, got " + format_exact(value));
}

}  // namespace riskplan
