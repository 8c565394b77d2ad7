// Located YAML readers of the scene loader (lang/scene_yaml.hpp): node -> value, with
// file:line:col diagnostics.
#include "lang/scene_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "lang/pose.hpp"
#include "lang/text.hpp"

namespace rsc {

std::array<double, 4> quat_from_rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {sr * cp * cy - cr * sp * sy,   // x
          cr * sp * cy + sr * cp * sy,   // y
          cr * cp * sy - sr * sp * cy,   // z
          cr * cp * cy + sr * sp * sy};  // w
}

namespace scene_yaml {

namespace fs = std::filesystem;

namespace {

constexpr double kUnitTolerance = 1e-6;

}  // namespace

/// A number formatted for messages: shortest form that reads back, at most 10 digits.
std::string num(double v) { return format_general(v, 10); }

/// "80000000 bytes (76.3 MiB)" for messages about file sizes.
std::string bytes(std::uintmax_t n) {
  std::string out = std::to_string(n) + " bytes";
  if (n >= (std::uintmax_t{1} << 20)) {
    std::string m = format_fixed(static_cast<double>(n) / static_cast<double>(std::uintmax_t{1} << 20), 1);
    if (m.size() > 2 && m.compare(m.size() - 2, 2, ".0") == 0) m.resize(m.size() - 2);
    out += " (" + m + " MiB)";
  }
  return out;
}

std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "`";
  if (s.size() > kMax) {
    out.append(s.substr(0, kMax));
    out += "...";
  } else {
    out.append(s);
  }
  out += '`';
  return out;
}

/// "`a`, `b`, `c`" — at most 12 names, then "and N more".
std::string backticked_list(const std::vector<std::string>& v) {
  constexpr std::size_t kShown = 12;
  std::vector<std::string> q;
  q.reserve(std::min(v.size(), kShown));
  for (std::size_t i = 0; i < v.size() && i < kShown; ++i) q.push_back("`" + v[i] + "`");
  std::string out = join(q);
  if (v.size() > kShown) out += " and " + std::to_string(v.size() - kShown) + " more";
  return out;
}

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s[0])) return false;
  return std::all_of(s.begin(), s.end(), [&](char c) { return alpha(c) || digit(c); });
}

/// Words the LTLf syntax reserves: an object, class or location may not be called so.
bool is_reserved(std::string_view s) {
  static const std::set<std::string, std::less<>> words = {"true", "false", "X", "WX", "F", "G", "U", "W",
                                                           "R", "at", "holding", "else"};
  return words.count(s) > 0;
}

/// "object `w1`" when the entry has a plain `name`, else "an object".
std::string entry_what(const YAML::Node& n, const std::string& kind) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "name" && it->second.IsScalar())
        return kind + " " + quote(it->second.Scalar());
    }
  }
  return (std::string("aeiou").find(kind[0]) != std::string::npos ? "an " : "a ") + kind;
}

Reader::Reader(std::string_view text, std::string file, std::string base_dir, const LoadOptions& opts)
    : text_(text), file_(std::move(file)), base_dir_(std::move(base_dir)), opts_(opts) {
  std::size_t p = 0;
  line_starts_.push_back(0);
  while ((p = text_.find('\n', p)) != std::string_view::npos) line_starts_.push_back(++p);
}

SrcLoc Reader::loc(const YAML::Node& n) const {
  try {
    YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  } catch (const YAML::Exception&) {
    return {file_, 0, 0};
  }
}

SrcLoc Reader::vloc(const YAML::Node& n, const SrcLoc& ctx) const {
  if (!n.IsDefined() || n.IsNull()) return ctx;
  SrcLoc l = loc(n);
  return l.line > 0 ? l : ctx;
}

SrcLoc Reader::loc_of_pos(std::size_t pos) const {
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), pos);
  std::size_t line = static_cast<std::size_t>(it - line_starts_.begin());  // 1-based
  return {file_, static_cast<int>(line), static_cast<int>(pos - line_starts_[line - 1]) + 1};
}

std::string Reader::what_is(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return quote(n.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
  }
  return "nothing";
}

std::optional<Fields> Reader::map(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                  const std::vector<std::string>& allowed, const std::vector<std::string>& required,
                                  const std::string& missing_hint) {
  if (!n.IsMap()) {
    std::string hint;
    if (!required.empty()) hint = "expected keys: " + backticked_list(allowed);
    error(vloc(n, ctx), std::string(what) + " must be a map, not " + what_is(n), hint);
    return std::nullopt;
  }
  Fields f;
  f.where = ctx;
  std::vector<std::string> typos;  // allowed keys an unknown key probably meant
  std::map<std::string, SrcLoc> seen;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node k = it->first;  // a copy: `it->` yields a temporary proxy
    SrcLoc kl = loc(k);
    if (!k.IsScalar()) {
      error(kl, "keys must be plain names, not " + what_is(k));
      continue;
    }
    std::string key = k.Scalar();
    if (auto prev = seen.find(key); prev != seen.end()) {
      error(kl, "duplicate key " + quote(key) + " in " + std::string(what),
            "the first one is on line " + std::to_string(prev->second.line) + "; remove one of them");
      continue;
    }
    seen.emplace(key, kl);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string m = closest_match(key, allowed);
      std::string hint = m.empty() ? "allowed keys here: " + backticked_list(allowed) : "did you mean `" + m + "`?";
      if (!m.empty()) typos.push_back(m);
      error(kl, "unknown key " + quote(key) + " in " + std::string(what), hint);
      continue;
    }
    f.entries.push_back({key, k, it->second});
  }
  std::vector<std::string> missing;
  for (const std::string& r : required) {
    if (seen.count(r) || std::find(typos.begin(), typos.end(), r) != typos.end()) continue;
    missing.push_back("`" + r + "`");
  }
  if (!missing.empty()) {
    const bool several = missing.size() > 1;
    std::string keys = missing.back();
    if (several) {
      missing.pop_back();
      keys = join(missing) + " and " + keys;
    }
    error(ctx, std::string(what) + " is missing the required key" + (several ? "s " : " ") + keys, missing_hint);
  }
  return f;
}

std::optional<std::vector<YAML::Node>> Reader::list(const YAML::Node& n, const SrcLoc& ctx, std::string_view what) {
  if (!n.IsSequence()) {
    error(vloc(n, ctx), std::string(what) + " must be a list, not " + what_is(n),
          n.IsMap() ? "start each entry of the list with `- `, or write it as `[a, b, ...]`" : "");
    return std::nullopt;
  }
  std::vector<YAML::Node> out;
  for (auto it = n.begin(); it != n.end(); ++it) out.push_back(*it);
  return out;
}

std::optional<double> Reader::number(const YAML::Node& n, const SrcLoc& ctx, std::string_view what, Sign sign) {
  SrcLoc l = vloc(n, ctx);
  if (!n.IsScalar()) {
    error(l, std::string(what) + " must be a number, not " + what_is(n));
    return std::nullopt;
  }
  double v = 0;
  if (!YAML::convert<double>::decode(n, v)) {
    error(l, std::string(what) + " must be a number, not " + what_is(n));
    return std::nullopt;
  }
  if (!std::isfinite(v)) {
    error(l, std::string(what) + " must be a finite number, not " + what_is(n));
    return std::nullopt;
  }
  switch (sign) {
    case Sign::Any: break;
    case Sign::Positive:
      if (!(v > 0)) {
        error(l, std::string(what) + " must be greater than 0, not " + what_is(n));
        return std::nullopt;
      }
      break;
    case Sign::NonNegative:
      if (v < 0) {
        error(l, std::string(what) + " must not be negative, not " + what_is(n));
        return std::nullopt;
      }
      break;
  }
  return v;
}

std::optional<long long> Reader::integer(const YAML::Node& n, const SrcLoc& ctx, std::string_view what, long long lo,
                                         long long hi) {
  SrcLoc l = vloc(n, ctx);
  if (!n.IsScalar()) {
    error(l, std::string(what) + " must be a whole number, not " + what_is(n));
    return std::nullopt;
  }
  const std::string& t = n.Scalar();
  long long v = 0;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec == std::errc::result_out_of_range) {
    error(l, std::string(what) + " is too large: " + what_is(n));
    return std::nullopt;
  }
  if (ec != std::errc{} || p != e) {
    error(l, std::string(what) + " must be a whole number, not " + what_is(n));
    return std::nullopt;
  }
  if (v < lo || v > hi) {
    std::string range = lo == 0 && hi >= std::numeric_limits<int>::max() ? "must not be negative"
                        : lo == 1 && hi >= std::numeric_limits<int>::max()
                            ? "must be at least 1"
                            : "must be between " + std::to_string(lo) + " and " + std::to_string(hi);
    error(l, std::string(what) + " " + range + ", not " + what_is(n));
    return std::nullopt;
  }
  return v;
}

std::optional<long long> Reader::bounded_count(const Entry& x, std::string_view what, long long lo, long long limit,
                                               const std::string& hint) {
  const SrcLoc l = loc(x.key_node);
  auto v = integer(x.value, l, what, lo, std::numeric_limits<long long>::max());
  if (!v) return std::nullopt;
  if (*v > limit) {
    limit_error(vloc(x.value, l), std::string(what) + " is " + std::to_string(*v) + "; the limit is " +
                                      std::to_string(limit),
                hint);
    return std::nullopt;
  }
  return v;
}

bool Reader::list_within(const std::vector<YAML::Node>& items, const SrcLoc& where, std::string_view what,
                         std::size_t limit, const std::string& hint) {
  if (items.size() <= limit) return true;
  limit_error(where, "the scene has " + std::to_string(items.size()) + " " + std::string(what) + "; the limit is " +
                         std::to_string(limit),
              hint);
  return false;
}

std::optional<std::string> Reader::string(const YAML::Node& n, const SrcLoc& ctx, std::string_view what) {
  if (!n.IsScalar()) {
    error(vloc(n, ctx), std::string(what) + " must be a string, not " + what_is(n));
    return std::nullopt;
  }
  return n.Scalar();
}

std::optional<std::string> Reader::name(const YAML::Node& n, const SrcLoc& ctx, std::string_view what) {
  auto s = string(n, ctx, what);
  if (!s) return std::nullopt;
  if (!is_identifier(*s)) {
    error(vloc(n, ctx), std::string(what) + " " + quote(*s) + " is not a valid name",
          "names start with a letter or `_` and contain only letters, digits and `_`");
    return std::nullopt;
  }
  if (is_reserved(*s)) {
    error(vloc(n, ctx), std::string(what) + " " + quote(*s) + " is a reserved word",
          "`true`, `false`, `X`, `WX`, `F`, `G`, `U`, `W`, `R`, `at`, `holding` and `else` cannot be names");
    return std::nullopt;
  }
  return s;
}

std::optional<std::vector<double>> Reader::numbers(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                                   std::size_t count, Sign sign) {
  auto items = list(n, ctx, what);
  if (!items) return std::nullopt;
  if (count > 0 && items->size() != count) {
    error(vloc(n, ctx),
          std::string(what) + " must have " + std::to_string(count) + " numbers, not " + std::to_string(items->size()));
    return std::nullopt;
  }
  std::vector<double> out;
  bool ok = true;
  for (const YAML::Node& i : *items) {
    auto v = number(i, vloc(n, ctx), std::string("each value of ") + std::string(what), sign);
    if (v) out.push_back(*v);
    else ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

std::optional<Pose> Reader::pose(const YAML::Node& n, const SrcLoc& ctx, std::string_view what) {
  auto f = map(n, ctx, what, {"xyz", "rpy", "quat"}, {});
  if (!f) return std::nullopt;
  Pose p;
  bool ok = true;
  if (const Entry* e = f->find("xyz")) {
    auto v = numbers(e->value, loc(e->key_node), "`xyz`", 3, Sign::Any);
    if (v) std::copy(v->begin(), v->end(), p.xyz.begin());
    else ok = false;
  }
  const Entry* rpy = f->find("rpy");
  const Entry* q = f->find("quat");
  if (rpy && q) {
    error(loc(q->key_node), std::string(what) + " has both `rpy` and `quat`", "give the rotation one way only");
    return std::nullopt;
  }
  if (rpy) {
    auto v = numbers(rpy->value, loc(rpy->key_node), "`rpy`", 3, Sign::Any);
    if (v) p.quat = quat_from_rpy((*v)[0], (*v)[1], (*v)[2]);
    else ok = false;
  }
  if (q) {
    auto v = numbers(q->value, loc(q->key_node), "`quat`", 4, Sign::Any);
    if (v) {
      double norm = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2] + (*v)[3] * (*v)[3]);
      if (std::abs(norm - 1) > kUnitTolerance) {
        std::string hint = "a rotation quaternion [x, y, z, w] has length 1";
        if (norm > 0) {
          hint += "; normalised it is [" + num((*v)[0] / norm) + ", " + num((*v)[1] / norm) + ", " +
                  num((*v)[2] / norm) + ", " + num((*v)[3] / norm) + "]";
        }
        error(vloc(q->value, loc(q->key_node)), "`quat` is not a unit quaternion (its length is " + num(norm) + ")",
              hint);
        ok = false;
      } else {
        for (std::size_t i = 0; i < 4; ++i) p.quat[i] = (*v)[i] / norm;
      }
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return p;
}

std::optional<std::string> Reader::file_path(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                             std::string_view kind, std::uintmax_t max_bytes,
                                             const std::string& too_large_hint) {
  auto s = string(n, ctx, what);
  if (!s) return std::nullopt;
  if (s->empty()) {
    error(vloc(n, ctx), std::string(what) + " is empty");
    return std::nullopt;
  }
  fs::path p(*s);
  if (p.is_relative()) p = fs::path(base_dir_) / p;
  p = p.lexically_normal();
  if (opts_.check_files) {
    std::error_code ec;
    bool exists = fs::exists(p, ec);
    if (!exists || ec) {
      error(vloc(n, ctx), std::string(kind) + " file " + quote(*s) + " not found",
            "paths are relative to the directory of the scene file");
      return std::nullopt;
    }
    if (!fs::is_regular_file(p, ec)) {
      error(vloc(n, ctx), std::string(kind) + " file " + quote(*s) + " is not a regular file");
      return std::nullopt;
    }
    std::ifstream probe(p, std::ios::binary);
    if (!probe) {
      error(vloc(n, ctx), std::string(kind) + " file " + quote(*s) + " cannot be read");
      return std::nullopt;
    }
    // Checked before anything parses the file (huge inputs are refused).
    const std::uintmax_t size = fs::file_size(p, ec);
    if (max_bytes > 0 && !ec && size > max_bytes) {
      limit_error(vloc(n, ctx),
                  std::string(kind) + " file " + quote(*s) + " is too large (" + bytes(size) + "; the limit is " +
                      bytes(max_bytes) + ")",
                  too_large_hint);
      return std::nullopt;
    }
  }
  return p.string();
}

std::optional<Shape> Reader::shape(const YAML::Node& n, const SrcLoc& ctx, std::string_view what) {
  auto f = map(n, ctx, what, {"box", "cylinder", "capsule", "sphere", "mesh", "scale"}, {});
  if (!f) return std::nullopt;
  std::vector<const Entry*> given;
  for (const Entry& e : f->entries)
    if (e.key != "scale") given.push_back(&e);
  if (given.empty()) {
    error(ctx, std::string(what) + " names no shape", "give one of `box`, `cylinder`, `capsule`, `sphere`, `mesh`");
    return std::nullopt;
  }
  if (given.size() > 1) {
    error(loc(given[1]->key_node), std::string(what) + " gives more than one shape (`" + given[0]->key + "` and `" +
                                       given[1]->key + "`)",
          "a shape is exactly one of `box`, `cylinder`, `capsule`, `sphere`, `mesh`");
    return std::nullopt;
  }
  const Entry& e = *given[0];
  SrcLoc kl = loc(e.key_node);
  Shape s;
  s.loc = kl;
  if (const Entry* sc = f->find("scale"); sc && e.key != "mesh") {
    error(loc(sc->key_node), "`scale` applies only to a `mesh` shape");
    return std::nullopt;
  }
  if (e.key == "box") {
    s.kind = Shape::Kind::Box;
    auto v = numbers(e.value, kl, "`box`", 3, Sign::Positive);
    if (!v) return std::nullopt;
    std::copy(v->begin(), v->end(), s.size.begin());
  } else if (e.key == "sphere") {
    s.kind = Shape::Kind::Sphere;
    auto g = map(e.value, kl, "`sphere`", {"radius"}, {"radius"});
    if (!g) return std::nullopt;
    const Entry* r = g->find("radius");
    if (!r) return std::nullopt;
    auto v = number(r->value, loc(r->key_node), "`radius`", Sign::Positive);
    if (!v) return std::nullopt;
    s.radius = *v;
  } else if (e.key == "cylinder" || e.key == "capsule") {
    s.kind = e.key == "cylinder" ? Shape::Kind::Cylinder : Shape::Kind::Capsule;
    auto g = map(e.value, kl, "`" + e.key + "`", {"radius", "length"}, {"radius", "length"});
    if (!g) return std::nullopt;
    const Entry* r = g->find("radius");
    const Entry* l = g->find("length");
    if (!r || !l) return std::nullopt;
    auto rv = number(r->value, loc(r->key_node), "`radius`", Sign::Positive);
    auto lv = number(l->value, loc(l->key_node), "`length`", e.key == "capsule" ? Sign::NonNegative : Sign::Positive);
    if (!rv || !lv) return std::nullopt;
    s.radius = *rv;
    s.length = *lv;
  } else {
    s.kind = Shape::Kind::Mesh;
    auto str = string(e.value, kl, "`mesh`");
    if (!str) return std::nullopt;
    std::string ext = fs::path(*str).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".stl" && ext != ".obj" && ext != ".dae") {
      error(vloc(e.value, kl), "mesh file " + quote(*str) + " is not STL, OBJ or DAE",
            "use a file ending in .stl, .obj or .dae");
      return std::nullopt;
    }
    auto p = file_path(e.value, kl, "`mesh`", "mesh", opts_.max_mesh_bytes,
                       "decimate the mesh (e.g. quadric edge collapse in MeshLab or Blender) to a few thousand "
                       "triangles, or use a primitive shape (`box`, `cylinder`, `capsule`, `sphere`)");
    if (!p) return std::nullopt;
    s.mesh = *p;
    if (const Entry* sc = f->find("scale")) {
      auto v = numbers(sc->value, loc(sc->key_node), "`scale`", 3, Sign::Positive);
      if (!v) return std::nullopt;
      std::copy(v->begin(), v->end(), s.scale.begin());
    }
  }
  return s;
}

bool Reader::unique_name(const std::string& name, const YAML::Node& node, const SrcLoc& ctx, std::string_view kind,
                         std::map<std::string, SrcLoc>& seen) {
  const SrcLoc at = vloc(node, ctx);
  if (auto prev = seen.find(name); prev != seen.end()) {
    error(at, "duplicate " + std::string(kind) + " name " + quote(name),
          "the first is on line " + std::to_string(prev->second.line) + "; names are unique per kind");
    return false;
  }
  seen.emplace(name, at);
  return true;
}

std::vector<std::string> Reader::name_list(const YAML::Node& n, const SrcLoc& ctx, std::string_view what,
                                           std::vector<SrcLoc>* locs) {
  std::vector<std::string> out;
  auto items = list(n, ctx, what);
  if (!items) return out;
  for (const YAML::Node& i : *items) {
    auto s = name(i, vloc(n, ctx), std::string("each entry of ") + std::string(what));
    if (!s) continue;
    out.push_back(*s);
    if (locs) locs->push_back(vloc(i, ctx));
  }
  return out;
}

}  // namespace scene_yaml

}  // namespace rsc
