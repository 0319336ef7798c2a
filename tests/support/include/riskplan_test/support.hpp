#pragma once
// Helpers shared by every test executable.

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "riskplan/core/geoid.hpp"
#include "riskplan/core/grid.hpp"

namespace riskplan::test {

/// The repository's top folder (for example missions and data).
std::filesystem::path source_dir();
/// The build folder (for programs built by the project, e.g. mission-planner).
std::filesystem::path binary_dir();

/// A fresh empty folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes text to a file (creating folders), for tests that build input files.
void write_text(const std::filesystem::path& file, const std::string& text);
/// Reads a whole file.
std::string read_text(const std::filesystem::path& file);

/// Runs `read` and checks that it throws riskplan::FileError whose message holds every fragment
/// (adds a test failure otherwise).
void expect_file_error(const std::function<void()>& read,
                       const std::vector<std::string>& fragments);

/// The EGM96 geoid of Debian's proj-data (tools/setup.sh installs it).
std::shared_ptr<const Geoid> egm96();

/// What a finished child process left behind.
struct CommandResult {
  int exit_code = -1;
  std::string stdout_text;
  std::string stderr_text;
};

/// Runs a shell command line, capturing stdout and stderr separately (stdin is /dev/null).
CommandResult run_command(const std::string& command_line);

/// Quotes a path or argument for the shell.
std::string shell_quote(const std::string& text);

/// The launcher prefix that runs a command on `ranks` MPI processes ("mpirun ... -np N "), with
/// the flags CI needs: it runs as root in a container with two cores.
std::string mpirun_prefix(int ranks);

/// A grid geometry with the north-west corner at (north_m, west_m).
GridGeometry make_geometry(std::size_t rows, std::size_t cols, double cell_m, double north_m = 0.0,
                           double west_m = 0.0);

}  // namespace riskplan::test
