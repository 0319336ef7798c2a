#include "riskplan/core/file_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "riskplan/core/error.hpp"
#include "riskplan_test/support.hpp"

namespace riskplan {
namespace {

using ::testing::HasSubstr;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(FileIo, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const test::TempDir dir;
  const auto file = dir.path() / "out.txt";
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  EXPECT_EQ(slurp(file), "second");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

TEST(FileIo, OutputSetRefusesAnInputByInodeNotByName) {
  const test::TempDir dir;
  const auto input = dir.path() / "mission.yaml";
  write_file_atomically(input, "keep me");
  std::filesystem::create_hard_link(input, dir.path() / "alias.yaml");
  OutputSet outputs({input});
  EXPECT_THAT([&] { outputs.stage(dir.path() / "alias.yaml"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("alias.yaml")));
  EXPECT_EQ(slurp(input), "keep me");
}

TEST(FileIo, UncommittedOutputSetLeavesPreviousFilesIntact) {
  const test::TempDir dir;
  const auto a = dir.path() / "a.csv";
  write_file_atomically(a, "old");
  {
    OutputSet outputs;
    outputs.stage_text(a, "new");
    outputs.stage_text(dir.path() / "b.csv", "new b");
  }  // destroyed without commit, as when a later output fails
  EXPECT_EQ(slurp(a), "old");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "b.csv"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
  OutputSet outputs;
  outputs.stage_text(a, "new");
  outputs.commit();
  EXPECT_EQ(slurp(a), "new");
}

TEST(FileIo, DevicesAndFoldersAreRefusedAsInputs) {
  EXPECT_THROW(read_regular_file("/dev/zero", 1000), FileError);
  EXPECT_THROW(read_regular_file("/tmp", 1000), FileError);
  const test::TempDir dir;
  write_file_atomically(dir.path() / "big", std::string(100, 'x'));
  EXPECT_THAT([&] { read_regular_file(dir.path() / "big", 99); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("99-byte limit")));
  EXPECT_EQ(read_regular_file(dir.path() / "big", 100).size(), 100u);
}

}  // namespace
}  // namespace riskplan
