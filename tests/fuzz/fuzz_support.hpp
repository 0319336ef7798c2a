#pragma once
// Shared by the libFuzzer targets (tests/fuzz/*_fuzz.cpp): a per-process scratch file for readers
// that take a path, and the rule every target follows: riskplan::Error is the expected refusal of
// a bad input; anything else escaping (std::bad_alloc, std::length_error, a foreign exception)
// terminates the process, which libFuzzer reports as a crash.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

#include "riskplan/core/error.hpp"
#include "riskplan/core/memory_budget.hpp"

namespace riskplan::fuzz {

/// The name every scratch file of this process starts with (GDAL may add sidecars, e.g. .gfs).
inline std::string scratch_prefix() {
  return "riskplan-fuzz-" + std::to_string(::getpid());
}

/// Writes the input to a scratch file of this process with `extension` and returns its path.
inline std::filesystem::path scratch_file(const std::uint8_t* data, std::size_t size,
                                          std::string_view extension) {
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (scratch_prefix() + std::string(extension));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

/// Removes this process's scratch files and their sidecars (the replay program calls it when it
/// is done; tools/run-fuzz.sh gives libFuzzer a temporary folder of its own instead).
inline void remove_scratch_files() {
  std::error_code ec;
  const std::string prefix = scratch_prefix() + ".";
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::temp_directory_path(), ec)) {
    if (entry.path().filename().string().rfind(prefix, 0) == 0)
      std::filesystem::remove(entry.path(), ec);
  }
}

/// The memory budget the raster targets read with: 0.4 GB, below the fuzzers' -malloc_limit_mb
/// of 1024 (tools/run-fuzz.sh). Every allocation a reader's budget checks let through then fits
/// under the limit, so an allocation the checks do not bound shows up as a crash.
inline riskplan::MemoryBudget fuzz_budget() {
  return riskplan::MemoryBudget::from_gb(0.4);
}

/// The input as text.
inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `body`; riskplan::Error (the documented refusal) is swallowed, anything else escapes.
template <typename Body>
int run_refusing(Body&& body) {
  try {
    body();
  } catch (const riskplan::Error&) {
  }
  return 0;
}

}  // namespace riskplan::fuzz
