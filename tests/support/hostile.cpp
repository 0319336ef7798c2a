#include "riskplan_test/hostile.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace riskplan::test {

namespace fs = std::filesystem;

std::uint64_t file_hash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::uint64_t hash = 14695981039346656037ULL;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    hash ^= static_cast<unsigned char>(*it);
    hash *= 1099511628211ULL;
  }
  return hash;
}

std::map<fs::path, std::uint64_t> hash_tree(const fs::path& folder) {
  std::map<fs::path, std::uint64_t> hashes;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.is_regular_file())
      hashes[entry.path()] = file_hash(entry.path());
  }
  return hashes;
}

ExampleCopy::ExampleCopy(const std::string& from, const std::string& to) {
  const fs::path examples = source_dir() / "missions" / "examples";
  std::string text = read_text(examples / "coastal_town.yaml");
  if (!from.empty()) {
    const auto at = text.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "'" << from << "' is not in coastal_town.yaml";
    } else {
      text.replace(at, from.size(), to);
    }
  }
  write_text(mission(), text);
  fs::copy(examples / "data", dir_ / "data", fs::copy_options::recursive);
}

}  // namespace riskplan::test
