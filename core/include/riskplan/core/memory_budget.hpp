#pragma once
// A memory budget checked before anything sized by input is allocated (rasters, maps, samples,
// lattice states, kernels, files). A refusal names the option or key that sized the allocation,
// its value and the memory it would need, so a user can act on it.

#include <cstdint>
#include <string>

#include "riskplan/core/error.hpp"

namespace riskplan {

/// Thrown when an allocation sized by input would exceed the memory budget. Derived from Error, so
/// the CLI exits 2 with the message.
class ResourceError : public Error {
 public:
  using Error::Error;
};

/// How much memory one run may allocate for data sized by its input [bytes].
struct MemoryBudget {
  /// Default: half of the machine's physical memory (or of the cgroup limit, if lower). Half
  /// leaves room for the program, the OS and a second run, and a map that would need more than
  /// half the machine is better refused than paged out.
  static MemoryBudget machine_default();
  /// A budget of `gigabytes` GB (1e9 bytes). Throws InputError naming `what` for a non-finite,
  /// zero or negative value.
  static MemoryBudget from_gb(double gigabytes, const std::string& what = "--max-memory-gb");

  std::uint64_t bytes = 4'000'000'000ULL;  ///< budget [bytes]

  /// Throws ResourceError "<what> = <value> would need <N> GB, above the memory budget of <B> GB
  /// (--max-memory-gb or the mission key memory.max_gb)" when `needed_bytes` exceeds the budget.
  /// `what` names the option or key, `value` its value as the user wrote it.
  void require(double needed_bytes, const std::string& what, const std::string& value) const;
};

/// count * element_bytes as a double [bytes]: never overflows, so a 2^64 - 1 count reads as the
/// 1.8e19-byte request it is instead of wrapping round to a small number.
double bytes_for(double count, double element_bytes);

}  // namespace riskplan
