// Diagnostics: every error the toolchain reports carries a source place and, where it
// helps, a hint. Libraries collect them; only the `rsc` driver prints (STYLE.md 4, 5).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace rsc {

/// A place in a source file; line and column are 1-based, 0 means "unknown".
struct SrcLoc {
  std::string file;
  int line = 0;
  int col = 0;
  /// The same place moved `cols` characters to the right on the same line.
  [[nodiscard]] SrcLoc shifted(int cols) const { return {file, line, col + cols}; }
  friend bool operator==(const SrcLoc&, const SrcLoc&) = default;
};

enum class Severity : std::uint8_t { Error, Warning, Note };

/// What kind of failure an error reports, so that callers decide by type and never by the
/// message text (docs/exit-codes.md maps them to exit codes).
enum class DiagCode : std::uint8_t {
  Input,          ///< the input is wrong or unreadable (exit 1)
  ResourceLimit,  ///< a resource limit was exceeded (exit 4; message starts kResourceLimitPrefix)
};

/// The message of every resource-limit error starts with this (Diagnostics::limit_error).
inline constexpr std::string_view kResourceLimitPrefix = "resource limit: ";

struct Diagnostic {
  Severity severity = Severity::Error;
  SrcLoc loc;
  std::string message;
  std::string hint;  ///< e.g. "did you mean `support_1`?"; empty when none
  DiagCode code = DiagCode::Input;
};

/// Source texts by file name, so a diagnostic can show its line and a caret.
class SourceMap {
 public:
  void add(const std::string& file, std::string text);
  /// The text of line `line` (1-based) of `file`, without its newline; empty if unknown.
  [[nodiscard]] std::string_view line(const std::string& file, int line) const;

 private:
  std::map<std::string, std::string> texts_;
};

/// An ordered collection of diagnostics.
class Diagnostics {
 public:
  void error(SrcLoc loc, std::string message, std::string hint = {});
  void warning(SrcLoc loc, std::string message, std::string hint = {});
  void note(SrcLoc loc, std::string message, std::string hint = {});
  /// An error with code ResourceLimit; the message gets kResourceLimitPrefix in front.
  void limit_error(SrcLoc loc, std::string_view message, std::string hint = {});
  void add(Diagnostic d) { items_.push_back(std::move(d)); }
  void append(const Diagnostics& other);

  [[nodiscard]] bool has_errors() const;
  [[nodiscard]] std::size_t error_count() const;
  /// Whether some error has code `code`.
  [[nodiscard]] bool has_error(DiagCode code) const;
  [[nodiscard]] const std::vector<Diagnostic>& items() const { return items_; }
  [[nodiscard]] bool empty() const { return items_.empty(); }

  /// Sorts by (file, line, column), keeping the order of equal places; drops exact repeats.
  void sort();

  /// `file:line:col: error: message`, the source line, a caret under the column, and
  /// `  hint: ...` — one block per diagnostic, in the current order.
  [[nodiscard]] std::string render(const SourceMap& sources) const;

 private:
  std::vector<Diagnostic> items_;
};

/// True if `diags` holds a resource-limit error (code DiagCode::ResourceLimit).
[[nodiscard]] inline bool has_resource_limit_error(const Diagnostics& diags) {
  return diags.has_error(DiagCode::ResourceLimit);
}

/// The closest candidate to `word` by edit distance, if close enough to be a likely typo.
[[nodiscard]] std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

/// "did you mean `x`?" or empty.
[[nodiscard]] std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace rsc
