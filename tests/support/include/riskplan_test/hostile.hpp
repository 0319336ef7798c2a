#pragma once
// Fixtures of the hostile-input tests: a scratch copy of an example mission with its data, and
// content hashes of every file in a folder, so a test can prove no input was changed.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "riskplan_test/support.hpp"

namespace riskplan::test {

/// FNV-1a 64-bit hash of a file's bytes (not cryptographic: it detects changes, not attacks).
std::uint64_t file_hash(const std::filesystem::path& file);

/// The hash of every regular file under `folder` (recursively), by path.
std::map<std::filesystem::path, std::uint64_t> hash_tree(const std::filesystem::path& folder);

/// A scratch folder holding missions/examples/coastal_town.yaml as mission.yaml (with one text
/// replacement, when given) and a copy of missions/examples/data/, so a run may read and be
/// hostile to its files without touching the repository.
class ExampleCopy {
 public:
  /// `from` -> `to` replaced once in the mission text; an empty `from` copies it unchanged. A
  /// `from` not in the text is a test failure (the case would test nothing).
  explicit ExampleCopy(const std::string& from = "", const std::string& to = "");
  const std::filesystem::path& path() const { return dir_.path(); }
  std::filesystem::path mission() const { return dir_ / "mission.yaml"; }
  std::filesystem::path operator/(const std::string& name) const { return dir_ / name; }

 private:
  TempDir dir_;
};

}  // namespace riskplan::test
