// Writing outputs safely: names taken from scenes are sanitised so they cannot escape the
// output directory, and every file is written to a temporary name and renamed when
// complete, so an interrupted compile never leaves a half-written file that looks valid.
#pragma once

#include <string>
#include <vector>

#include "lang/diag.hpp"

namespace rsc {

/// A file name stem safe inside any directory: [A-Za-z0-9_.-] kept, others become '_',
/// no leading '.', never empty (becomes "scene"), at most 100 characters.
std::string safe_stem(const std::string& name);

/// Collects outputs in memory and writes them all at the end (temporary + rename).
class OutputSet {
 public:
  explicit OutputSet(std::string dir) : dir_(std::move(dir)) {}
  /// `file` must be a plain file name (no directory part); checked.
  void add(const std::string& file, std::string content);
  /// Creates the directory if needed and writes every file atomically. Returns false and
  /// adds an error to `diags` on the first failure (files already renamed stay complete).
  bool commit(Diagnostics& diags) const;
  [[nodiscard]] std::vector<std::string> paths() const;
  [[nodiscard]] const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;
};

/// Reads a whole file; false if it cannot be read.
bool read_file(const std::string& path, std::string& out);

}  // namespace rsc
