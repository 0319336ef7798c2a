#include "riskplan/core/memory_budget.hpp"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "riskplan/core/format.hpp"

namespace riskplan {
namespace {

std::string gigabytes(double bytes) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g", bytes / 1e9);
  return text;
}

// The cgroup v2 limit of this process, or 0 when there is none ("max") or it cannot be read.
double cgroup_limit_bytes() {
  std::ifstream in("/sys/fs/cgroup/memory.max");
  std::string text;
  if (!(in >> text) || text == "max")
    return 0.0;
  try {
    return std::stod(text);
  } catch (const std::exception&) {
    return 0.0;
  }
}

}  // namespace

MemoryBudget MemoryBudget::machine_default() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  double physical = pages > 0 && page_size > 0 ? double(pages) * double(page_size) : 8e9;
  const double cgroup = cgroup_limit_bytes();
  if (cgroup > 0.0 && cgroup < physical)
    physical = cgroup;
  MemoryBudget budget;
  budget.bytes = static_cast<std::uint64_t>(physical / 2.0);
  return budget;
}

MemoryBudget MemoryBudget::from_gb(double gigabytes_value, const std::string& what) {
  require_positive(gigabytes_value, what);
  if (gigabytes_value > 1e6)
    throw InputError(what + " must be at most 1000000 (GB), got " + format_exact(gigabytes_value));
  MemoryBudget budget;
  budget.bytes = static_cast<std::uint64_t>(gigabytes_value * 1e9);
  return budget;
}

void MemoryBudget::require(double needed_bytes, const std::string& what,
                           const std::string& value) const {
  if (std::isfinite(needed_bytes) && needed_bytes <= double(bytes))
    return;
  throw ResourceError(what + " = " + value + " would need " + gigabytes(needed_bytes) +
                      " GB, above the memory budget of " + gigabytes(double(bytes)) +
                      " GB (raise it with --max-memory-gb or the mission key memory.max_gb)");
}

double bytes_for(double count, double element_bytes) {
  return count * element_bytes;
}

}  // namespace riskplan
