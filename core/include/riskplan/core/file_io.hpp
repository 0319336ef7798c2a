#pragma once
// Safe file I/O for every module and tool: inputs are regular files read with a size limit,
// outputs are written atomically (temporary file in the same folder, flushed, renamed) and never
// onto a file the run read.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace riskplan {

/// Which file a path names on disk (device and inode), so two names of one file compare equal.
struct FileIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const FileIdentity&) const = default;
  /// The identity of an existing file, std::nullopt when nothing exists at `path`.
  static std::optional<FileIdentity> of(const std::filesystem::path& path);
};

/// Reads a whole regular file. Throws FileError naming the file when it does not exist, is a
/// device, FIFO, socket or folder, cannot be read, or is larger than `max_bytes`.
std::string read_regular_file(const std::filesystem::path& path, std::uint64_t max_bytes);

/// Throws FileError naming the file unless `path` is an existing regular file (devices, FIFOs,
/// sockets and folders are refused; symbolic links are followed).
void require_regular_file(const std::filesystem::path& path);

/// Writes `content` to `path` atomically: a temporary file beside it, flushed and fsync'ed, then
/// renamed over `path`. On any failure (e.g. ENOSPC) `path` keeps its previous content and the
/// temporary file is removed; throws FileError naming `path` and the reason (also when `path` is
/// a folder, device, FIFO or socket: those are never replaced).
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

/// A set of output files written all-or-nothing, never onto a file the run read.
///
/// Each output is first written to a temporary path in its own folder (`stage()`); `commit()`
/// renames them all onto their final names. Staging is where writes fail (full disk, permission),
/// and a failure there leaves every previous output intact; the destructor removes the temporary
/// files of a set that was not committed. Renames within one folder do not need space, so after
/// staging succeeds the set lands whole.
class OutputSet {
 public:
  /// `inputs`: every file the run read (mission, layers, imported routes, caches).
  explicit OutputSet(std::vector<std::filesystem::path> inputs = {});
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// Adds a file the run read; an output onto it is refused.
  void add_input(const std::filesystem::path& input);
  /// Throws InputError naming both paths when `output` is (by device and inode) one of the
  /// inputs, or was already staged in this set.
  void require_not_input(const std::filesystem::path& output) const;
  /// A temporary path beside `final_path` to write the output to (hidden, same folder, same
  /// extension, so writers that choose their format by extension still do). Checks
  /// require_not_input; throws FileError when `final_path` is a folder, device, FIFO or socket.
  std::filesystem::path stage(const std::filesystem::path& final_path);
  /// Stages `content` for `final_path` (written and fsync'ed now). Throws FileError on failure.
  void stage_text(const std::filesystem::path& final_path, std::string_view content);
  /// Stages `final_path` and calls `write(temporary path)`: for writers that open files
  /// themselves (GDAL, libpng). What `write` throws propagates; the temporary is removed with
  /// the uncommitted set.
  void stage_with(const std::filesystem::path& final_path,
                  const std::function<void(const std::filesystem::path&)>& write);
  /// Flushes every staged file (throws FileError naming a file that was not written or cannot
  /// be flushed, before any rename), then renames them onto their final paths.
  void commit();
  /// The final paths staged so far, in order.
  std::vector<std::filesystem::path> outputs() const;

 private:
  struct Staged {
    std::filesystem::path final_path;
    std::filesystem::path temp_path;
    bool synced = false;  ///< written and fsync'ed by this set
  };
  std::vector<std::filesystem::path> inputs_;
  std::vector<Staged> staged_;
  bool committed_ = false;
};

}  // namespace riskplan
