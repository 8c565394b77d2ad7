// Writing outputs safely: names taken from scenes are sanitised so they cannot escape the
// output directory, and every file is written to a temporary name and renamed when
// complete, so an interrupted compile never leaves a half-written file that looks valid.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "lang/diag.hpp"

namespace rsc {

/// A file name stem safe inside any directory: [A-Za-z0-9_.-] kept, others become '_',
/// no leading '.', never empty (becomes "scene"), at most 100 characters.
std::string safe_stem(const std::string& name);

/// Collects outputs and writes them all at the end (temporary + rename). Small files are
/// held in memory (`add`); a large one is streamed to its temporary name at once
/// (`stream`) and only renamed by `commit`.
class OutputSet {
 public:
  explicit OutputSet(std::string dir) : dir_(std::move(dir)) {}
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  /// Removes the temporary files of streamed outputs that were not committed.
  ~OutputSet();
  /// `file` must be a plain file name (no directory part); checked.
  void add(const std::string& file, std::string content);
  /// Writes `file` now through `write`, to a temporary name in the directory (created if
  /// needed), without holding its content. Returns false and adds an error to `diags` when
  /// it cannot be written (nothing is left behind).
  bool stream(const std::string& file, const std::function<void(std::ostream&)>& write, Diagnostics& diags);
  /// Creates the directory if needed and writes every file atomically. Returns false and
  /// adds an error to `diags` on the first failure (files already renamed stay complete).
  bool commit(Diagnostics& diags);
  [[nodiscard]] std::vector<std::string> paths() const;
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  struct File {
    std::string name;
    std::string content;
    std::string streamed;  ///< temporary path of a streamed file (empty: `content`)
  };
  bool make_dir(Diagnostics& diags) const;
  [[nodiscard]] std::string tmp_path(const std::string& name) const;

  std::string dir_;
  std::vector<File> files_;
};

/// Reads a whole file; false if it cannot be read.
bool read_file(const std::string& path, std::string& out);

}  // namespace rsc
