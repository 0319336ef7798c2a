#include "riskplan/core/file_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>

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

TEST(FileIo, StagedFilesKeepTheirExtensionAndAreHidden) {
  const test::TempDir dir;
  OutputSet outputs;
  const auto temp = outputs.stage(dir.path() / "final.tif");
  EXPECT_EQ(temp.parent_path(), dir.path());
  EXPECT_EQ(temp.extension(), ".tif");
  EXPECT_EQ(temp.filename().string().front(), '.');
}

TEST(FileIo, AWriterThatWritesNothingFailsTheCommitBeforeAnyRename) {
  const test::TempDir dir;
  const auto a = dir.path() / "a.csv";
  const auto b = dir.path() / "b.png";
  write_file_atomically(a, "old a");
  write_file_atomically(b, "old b");
  OutputSet outputs;
  outputs.stage_text(a, "new a");
  outputs.stage_with(b, [](const std::filesystem::path&) {});  // "wrote" nothing
  EXPECT_THAT([&] { outputs.commit(); }, ::testing::ThrowsMessage<FileError>(HasSubstr("b.png")));
  EXPECT_EQ(slurp(a), "old a");
  EXPECT_EQ(slurp(b), "old b");
}

TEST(FileIo, FoldersAndDevicesAreNeverReplacedByAnOutput) {
  const test::TempDir dir;
  std::filesystem::create_directory(dir.path() / "sub");
  OutputSet outputs;
  EXPECT_THAT([&] { outputs.stage(dir.path() / "sub"); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("is a folder")));
  EXPECT_THAT([&] { write_file_atomically("/dev/null", "x"); },
              ::testing::ThrowsMessage<FileError>(HasSubstr("not a regular file")));
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST(FileIo, AnOutputWrittenTwiceInOneSetIsRefused) {
  const test::TempDir dir;
  OutputSet outputs;
  outputs.stage_text(dir.path() / "x.csv", "1");
  EXPECT_THAT([&] { outputs.stage_text(dir.path() / "." / "x.csv", "2"); },
              ::testing::ThrowsMessage<InputError>(HasSubstr("written twice")));
}

// A full disk, simulated by RLIMIT_FSIZE in a forked child (SIGXFSZ ignored, so write() returns
// EFBIG as it returns ENOSPC on a full disk): the existing file keeps its content and no
// temporary file is left behind.
TEST(FileIo, AFailedWriteOnAFullDiskLeavesTheExistingFileIntact) {
  const test::TempDir dir;
  const auto file = dir.path() / "result.csv";
  write_file_atomically(file, "previous result\n");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_file_atomically(file, std::string(100000, 'x'));
    } catch (const FileError& e) {
      const std::string what = e.what();
      ::_exit(what.find("result.csv") != std::string::npos ? 0 : 2);
    }
    ::_exit(1);  // the write was not refused
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of a signal";
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the write did not fail; 2: message lacks the file";
  EXPECT_EQ(slurp(file), "previous result\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

}  // namespace
}  // namespace riskplan
