// Located YAML readers of the scene loader (internal to lang/scene_load.cpp, not a public
// header): a yaml-cpp node becomes a checked value (a map with its allowed keys, a list, a
// number, a name, a pose, a shape, a file path), and every problem becomes a Diagnostic at the
// node's file:line:col, with a hint. They know nothing of the scene's sections; the schema walk
// (which section holds which keys, cross references) is lang/scene_load.cpp.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lang/scene.hpp"

namespace rsc::scene_yaml {

/// A number formatted for messages: shortest form that reads back, at most 10 digits.
[[nodiscard]] std::string num(double v);
/// "80000000 bytes (76.3 MiB)" for messages about file sizes.
[[nodiscard]] std::string bytes(std::uintmax_t n);
/// `s` in backticks, cut to 40 characters and "...".
[[nodiscard]] std::string quote(std::string_view s);
/// "`a`, `b`, `c`" — at most 12 names, then "and N more".
[[nodiscard]] std::string backticked_list(const std::vector<std::string>& v);
/// A letter or `_`, then letters, digits and `_`.
[[nodiscard]] bool is_identifier(std::string_view s);
/// Words the LTLf syntax reserves: an object, class or location may not be called so.
[[nodiscard]] bool is_reserved(std::string_view s);
/// "object `w1`" when the entry has a plain `name`, else "an object".
[[nodiscard]] std::string entry_what(const YAML::Node& n, const std::string& kind);

/// One `key: value` entry of a YAML map.
struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

/// The entries of a map that passed the key checks.
struct Fields {
  std::vector<Entry> entries;
  SrcLoc where;  ///< place of the map (or of the key introducing it)
  [[nodiscard]] const Entry* find(std::string_view k) const {
    for (const Entry& e : entries)
      if (e.key == k) return &e;
    return nullptr;
  }
};

enum class Sign : std::uint8_t { Any, Positive, NonNegative };

/// The readers, over one scene text. Each takes the node, the place to report when the node
/// has none of its own (`ctx`: the key that introduced it) and `what` it is for messages
/// ("`radius`"); it returns the value, or nullopt after putting an error into `diags`.
class Reader {
 public:
  Reader(std::string_view text, std::string file, std::string base_dir, const LoadOptions& opts);

  Diagnostics diags;

 protected:
  // ---- places -----------------------------------------------------------------------------
  [[nodiscard]] SrcLoc loc(const YAML::Node& n) const;
  /// Place of a value: its own mark, or (for an empty value, whose mark is the next token)
  /// the place of the key that introduced it.
  [[nodiscard]] SrcLoc vloc(const YAML::Node& n, const SrcLoc& ctx) const;
  /// Place of a byte offset into the text.
  [[nodiscard]] SrcLoc loc_of_pos(std::size_t pos) const;

  void error(const SrcLoc& l, std::string msg, std::string hint = {}) {
    diags.error(l, std::move(msg), std::move(hint));
  }
  /// An exceeded resource limit (lang/scene.hpp `limits`): code DiagCode::ResourceLimit.
  void limit_error(const SrcLoc& l, const std::string& msg, std::string hint) {
    diags.limit_error(l, msg, std::move(hint));
  }
  /// "nothing", "a list", "a map" or the scalar quoted: what a message says was found.
  [[nodiscard]] static std::string what_is(const YAML::Node& n);

  // ---- structure ----------------------------------------------------------------------------
  /// A map whose keys are all in `allowed` (unknown keys get a did-you-mean), each at most
  /// once, with every key of `required`.
  std::optional<Fields> map(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                            const std::vector<std::string>& allowed, const std::vector<std::string>& required,
                            const std::string& missing_hint = {});
  std::optional<std::vector<YAML::Node>> list(const YAML::Node& n, const SrcLoc& ctx, std::string_view what);
  /// A list section `what` with more than `limit` entries is refused (a resource limit).
  bool list_within(const std::vector<YAML::Node>& items, const SrcLoc& where, std::string_view what,
                   std::size_t limit, const std::string& hint);

  // ---- values -------------------------------------------------------------------------------
  std::optional<double> number(const YAML::Node& n, const SrcLoc& ctx, std::string_view what, Sign sign);
  std::optional<long long> integer(const YAML::Node& n, const SrcLoc& ctx, std::string_view what, long long lo,
                                   long long hi);
  /// A whole number >= lo of entry `x` that must not exceed `limit` (a resource limit).
  std::optional<long long> bounded_count(const Entry& x, std::string_view what, long long lo, long long limit,
                                         const std::string& hint);
  std::optional<std::string> string(const YAML::Node& n, const SrcLoc& ctx, std::string_view what);
  /// A string that is an identifier and not a reserved word.
  std::optional<std::string> name(const YAML::Node& n, const SrcLoc& ctx, std::string_view what);
  /// A list of numbers, exactly `count` of them unless `count` is 0.
  std::optional<std::vector<double>> numbers(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                             std::size_t count, Sign sign);
  /// `{xyz, rpy | quat}` (docs/rscene.md "Poses"); a quaternion must have length 1.
  std::optional<Pose> pose(const YAML::Node& n, const SrcLoc& ctx, std::string_view what);
  /// Exactly one of `box`, `cylinder`, `capsule`, `sphere`, `mesh` (with `scale`).
  std::optional<Shape> shape(const YAML::Node& n, const SrcLoc& ctx, std::string_view what);
  /// A path relative to the scene's directory; with LoadOptions::check_files, a readable
  /// regular file of at most `max_bytes` (0: no limit).
  std::optional<std::string> file_path(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                       std::string_view kind, std::uintmax_t max_bytes = 0,
                                       const std::string& too_large_hint = {});
  /// Records `name`, the value of `node`, in `seen`; false, with an error at the node, when
  /// a `kind` ("location") of that name came before: names are unique per kind.
  bool unique_name(const std::string& name, const YAML::Node& node, const SrcLoc& ctx, std::string_view kind,
                   std::map<std::string, SrcLoc>& seen);
  /// The names of a list; invalid entries are reported and skipped.
  std::vector<std::string> name_list(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                     std::vector<SrcLoc>* locs = nullptr);

  std::string_view text_;
  std::string file_;
  std::string base_dir_;
  const LoadOptions& opts_;
  std::vector<std::size_t> line_starts_;
};

}  // namespace rsc::scene_yaml
