// Replays inputs through a libFuzzer target in an ordinary build (gcc, Release or ASan): every
// file named on the command line, or every file in a folder named there, is passed to
// LLVMFuzzerTestOneInput once. A crash fails the CTest test that runs it; otherwise it prints
// how many inputs ran and exits 0 (exit 1 when no input was found: an empty corpus is a mistake).

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>()};
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t count = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    if (std::filesystem::is_directory(arg)) {
      for (const auto& entry : std::filesystem::directory_iterator(arg)) {
        if (entry.is_regular_file()) {
          replay(entry.path());
          ++count;
        }
      }
    } else if (std::filesystem::is_regular_file(arg)) {
      replay(arg);
      ++count;
    }
  }
  riskplan::fuzz::remove_scratch_files();
  std::printf("replayed %zu inputs\n", count);
  return count > 0 ? 0 : 1;
}
