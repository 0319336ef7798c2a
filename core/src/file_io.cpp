#include "riskplan/core/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "riskplan/core/error.hpp"
#include "riskplan/core/format.hpp"

namespace riskplan {
namespace fs = std::filesystem;
namespace {

// Appends piece by piece: GCC 12 reports a false -Wrestrict for "'" + std::string at -O3.
std::string quoted(const fs::path& path) {
  std::string text(1, '\'');
  text += path.string();
  text += '\'';
  return text;
}

// A unique hidden name beside `final_path`: same folder, so the rename stays on one file system,
// and the same extension, so writers that pick their format by it (GDAL, raster_io) still do.
fs::path temporary_beside(const fs::path& final_path) {
  static std::atomic<unsigned> counter{0};
  std::string name(1, '.');  // appended: GCC 12 warns falsely about "." + std::string&&
  name += final_path.stem().string();
  name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  name += final_path.extension().string();
  return final_path.parent_path() / name;
}

// An output may replace a regular file, never a folder, device, FIFO or socket (as root a rename
// would replace /dev/null itself).
void require_replaceable(const fs::path& final_path) {
  struct stat st {};
  if (::stat(final_path.c_str(), &st) != 0)
    return;
  if (S_ISDIR(st.st_mode))
    throw FileError(quoted(final_path) + ": is a folder, expected an output file name");
  if (!S_ISREG(st.st_mode))
    throw FileError(quoted(final_path) +
                    ": is not a regular file (a device, FIFO or socket is never replaced)");
}

// Flushes a file another writer (GDAL, libpng) produced, so the rename publishes whole content.
void sync_written(const fs::path& temp, const fs::path& target) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw FileError(quoted(target) + ": was not written (" + std::strerror(errno) + ")");
  const bool synced = ::fsync(fd) == 0;
  const std::string reason = synced ? "" : std::strerror(errno);
  ::close(fd);
  if (!synced)
    throw FileError(quoted(target) + ": cannot flush: " + reason);
}

void write_all(int fd, std::string_view content, const fs::path& target) {
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR)
        continue;
      throw FileError(quoted(target) + ": cannot write: " + std::strerror(errno));
    }
    data += n;
    left -= std::size_t(n);
  }
}

void write_and_sync(const fs::path& temp, std::string_view content, const fs::path& target) {
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw FileError(quoted(target) + ": cannot create: " + std::strerror(errno));
  try {
    write_all(fd, content, target);
    if (::fsync(fd) != 0)
      throw FileError(quoted(target) + ": cannot flush: " + std::strerror(errno));
  } catch (...) {
    ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (::close(fd) != 0) {
    ::unlink(temp.c_str());
    throw FileError(quoted(target) + ": cannot close: " + std::strerror(errno));
  }
}

void rename_onto(const fs::path& temp, const fs::path& final_path) {
  if (::rename(temp.c_str(), final_path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw FileError(quoted(final_path) + ": cannot replace: " + reason);
  }
}

}  // namespace

std::optional<FileIdentity> FileIdentity::of(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return std::nullopt;
  return FileIdentity{std::uint64_t(st.st_dev), std::uint64_t(st.st_ino)};
}

void require_regular_file(const fs::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw FileError(quoted(path) + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode))
    throw FileError(quoted(path) + ": is a folder, expected a file");
  if (!S_ISREG(st.st_mode))
    throw FileError(quoted(path) + ": is not a regular file (a device, FIFO or socket is refused)");
}

std::string read_regular_file(const fs::path& path, std::uint64_t max_bytes) {
  require_regular_file(path);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec)
    throw FileError(quoted(path) + ": cannot read its size: " + ec.message());
  if (size > max_bytes) {
    throw FileError(quoted(path) + ": is " + std::to_string(size) + " bytes, larger than the " +
                    std::to_string(max_bytes) + "-byte limit for this kind of file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw FileError(quoted(path) + ": cannot open for reading");
  std::string text(size, '\0');
  in.read(text.data(), std::streamsize(size));
  if (std::uint64_t(in.gcount()) != size)
    throw FileError(quoted(path) + ": changed while it was read");
  return text;
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  require_replaceable(path);
  const fs::path temp = temporary_beside(path);
  write_and_sync(temp, content, path);
  rename_onto(temp, path);
}

OutputSet::OutputSet(std::vector<fs::path> inputs) : inputs_(std::move(inputs)) {}

OutputSet::~OutputSet() {
  if (committed_)
    return;
  for (const auto& s : staged_)
    ::unlink(s.temp_path.c_str());
}

void OutputSet::add_input(const fs::path& input) {
  inputs_.push_back(input);
}

void OutputSet::require_not_input(const fs::path& output) const {
  const auto id = FileIdentity::of(output);
  for (const auto& s : staged_) {
    if (fs::weakly_canonical(s.final_path) == fs::weakly_canonical(output))
      throw InputError("output " + quoted(output) + " is written twice by this run");
  }
  if (!id)
    return;
  for (const auto& input : inputs_) {
    if (FileIdentity::of(input) == id) {
      throw InputError("output " + quoted(output) + " is the input " + quoted(input) +
                       " of this run; refusing to overwrite it (choose another output path)");
    }
  }
}

fs::path OutputSet::stage(const fs::path& final_path) {
  require_not_input(final_path);
  require_replaceable(final_path);
  staged_.push_back({final_path, temporary_beside(final_path), false});
  return staged_.back().temp_path;
}

void OutputSet::stage_text(const fs::path& final_path, std::string_view content) {
  const fs::path temp = stage(final_path);
  write_and_sync(temp, content, final_path);
  staged_.back().synced = true;
}

void OutputSet::stage_with(const fs::path& final_path,
                           const std::function<void(const fs::path&)>& write) {
  const fs::path temp = stage(final_path);
  try {
    write(temp);
  } catch (const FileError& e) {  // the writer names the temporary file; name the output too
    throw FileError(quoted(final_path) + ": cannot be written: " + e.what());
  }
}

void OutputSet::commit() {
  // Everything that can fail for lack of space or a missing file happens before the first rename.
  for (auto& s : staged_) {
    if (!s.synced)
      sync_written(s.temp_path, s.final_path);
    s.synced = true;
  }
  for (const auto& s : staged_)
    rename_onto(s.temp_path, s.final_path);
  committed_ = true;
}

std::vector<fs::path> OutputSet::outputs() const {
  std::vector<fs::path> out;
  for (const auto& s : staged_)
    out.push_back(s.final_path);
  return out;
}

}  // namespace riskplan
