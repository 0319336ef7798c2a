#include "riskplan_test/support.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "riskplan/core/error.hpp"

namespace riskplan::test {

std::filesystem::path source_dir() {
  if (const char* env = std::getenv("RISKPLAN_SOURCE_DIR"))
    return env;
  return RISKPLAN_SOURCE_DIR_DEFAULT;
}

std::filesystem::path binary_dir() {
  return RISKPLAN_BINARY_DIR_DEFAULT;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 1000; ++attempt) {
    auto candidate =
        base / ("riskplan-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    if (std::filesystem::create_directory(candidate)) {
      path_ = candidate;
      return;
    }
  }
  throw std::runtime_error("could not create a temporary folder under " + base.string());
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

void write_text(const std::filesystem::path& file, const std::string& text) {
  if (file.has_parent_path())
    std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out)
    throw std::runtime_error("could not write " + file.string());
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error("could not read " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::shared_ptr<const Geoid> egm96() {
  return std::make_shared<const Geoid>(Geoid::load());
}

void expect_file_error(const std::function<void()>& read,
                       const std::vector<std::string>& fragments) {
  try {
    read();
    ADD_FAILURE() << "no FileError thrown";
  } catch (const FileError& e) {
    const std::string message = e.what();
    for (const auto& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "'" << fragment << "' missing from: " << message;
    }
  }
}

std::string shell_quote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

std::string mpirun_prefix(int ranks) {
  return "mpirun --oversubscribe --allow-run-as-root -np " + std::to_string(ranks) + " ";
}

CommandResult run_command(const std::string& command_line) {
  TempDir scratch;
  const auto err_file = scratch / "stderr.txt";
  const std::string full = command_line + " < /dev/null 2> " + shell_quote(err_file.string());
  CommandResult result;
  FILE* pipe = ::popen(full.c_str(), "r");
  if (pipe == nullptr)
    throw std::runtime_error("could not run: " + command_line);
  char buffer[4096];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0)
    result.stdout_text.append(buffer, n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.stderr_text = read_text(err_file);
  return result;
}

GridGeometry make_geometry(std::size_t rows, std::size_t cols, double cell_m, double north_m,
                           double west_m) {
  GridGeometry g;
  g.rows = rows;
  g.cols = cols;
  g.cell_m = cell_m;
  g.north_m = north_m;
  g.west_m = west_m;
  return g;
}

}  // namespace riskplan::test
