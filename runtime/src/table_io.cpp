// The `.rstrat` binary format: writer, parser and validator (docs/rstrat.md).
// Every read is bounds-checked, every count is checked against the bytes that remain before
// anything is allocated, and every index and value is validated before the table is used.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <tuple>

#include "rsc/strategy_table.hpp"
#include "rsc/symmetry.hpp"

namespace rsc::rt {
namespace {

constexpr std::array<unsigned char, 8> kMagic = {0x89, 'R', 'S', 'T', 'R', 'A', 'T', '\n'};
constexpr std::size_t kHeaderSize = 24;

// Limits that keep a hostile file from asking for absurd work (docs/rstrat.md "Limits").
constexpr std::uint32_t kMaxObjects = 4096;
constexpr std::uint32_t kMaxLocations = 1u << 20;
constexpr std::uint32_t kMaxGrasps = 1u << 16;
constexpr std::uint32_t kMaxAtoms = 64;
constexpr std::uint32_t kMaxDof = 1024;
constexpr std::uint32_t kMaxString = 1u << 20;
constexpr std::uint32_t kExhaustiveAtoms = 10;  // DFA partition checked letter by letter up to this
constexpr std::uint32_t kMaxCubesPerState = 1024;  // above kExhaustiveAtoms (pairwise check)

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF: the
// one of zlib's crc32()).
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}
constexpr auto kCrcTable = make_crc_table();

std::uint32_t crc32(std::string_view s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) c = kCrcTable[(c ^ b) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// ---------------------------------------------------------------- writer

class Writer {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void f64(double d) {
    std::uint64_t v = 0;
    static_assert(sizeof v == sizeof d);
    std::memcpy(&v, &d, sizeof v);
    u64(v);
  }
  void count(std::size_t n) { u32(static_cast<std::uint32_t>(n)); }
  void str(const std::string& s) {
    count(s.size());
    out_.append(s);
  }
  void begin(const char (&tag)[5]) {
    out_.append(tag, 4);
    len_at_ = out_.size();
    u64(0);
  }
  void end() {
    std::uint64_t len = out_.size() - len_at_ - 8;
    for (int i = 0; i < 8; ++i) out_[len_at_ + i] = static_cast<char>((len >> (8 * i)) & 0xFFu);
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
  std::size_t len_at_ = 0;
};

void write_place(Writer& w, const PlaceGeom& p) {
  for (double v : p.xyz) w.f64(v);
  for (double v : p.quat) w.f64(v);
  w.f64(p.tolerance);
  w.f64(p.angle_tolerance);
}

// ---------------------------------------------------------------- reader

struct Fail {
  LoadError error = LoadError::Ok;
  std::string message;
};

class Reader {
 public:
  Reader(std::string_view data, std::size_t base, std::string section, Fail* fail)
      : data_(data), base_(base), section_(std::move(section)), fail_(fail) {}

  [[nodiscard]] bool ok() const { return fail_->error == LoadError::Ok; }
  [[nodiscard]] std::size_t remaining() const { return ok() ? data_.size() - pos_ : 0; }
  [[nodiscard]] std::size_t offset() const { return base_ + pos_; }

  void fail(LoadError e, const std::string& what) {
    if (!ok()) return;
    fail_->error = e;
    fail_->message = "section " + section_ + ", byte " + std::to_string(offset()) + ": " + what;
  }
  bool need(std::size_t n, const char* what) {
    if (!ok()) return false;
    if (data_.size() - pos_ < n) {
      fail(LoadError::Truncated, std::string(what) + " runs past the end of the section");
      return false;
    }
    return true;
  }
  std::uint8_t u8(const char* what) {
    if (!need(1, what)) return 0;
    return static_cast<unsigned char>(data_[pos_++]);
  }
  std::uint32_t u32(const char* what) {
    if (!need(4, what)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t{static_cast<unsigned char>(data_[pos_ + i])} << (8 * i);
    pos_ += 4;
    return v;
  }
  std::uint64_t u64(const char* what) {
    if (!need(8, what)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(data_[pos_ + i])} << (8 * i);
    pos_ += 8;
    return v;
  }
  double f64(const char* what) {
    std::uint64_t v = u64(what);
    double d = 0;
    std::memcpy(&d, &v, sizeof d);
    return d;
  }
  /// A count of elements of at least `min_size` bytes each, checked against what remains
  /// and against `limit`; 0 on failure.
  std::uint32_t count(const char* what, std::size_t min_size, std::uint64_t limit = 0xFFFFFFFFu) {
    std::uint32_t n = u32(what);
    if (!ok()) return 0;
    if (n > limit) {
      fail(LoadError::BadCount, std::string(what) + " = " + std::to_string(n) + " exceeds the limit " +
                                    std::to_string(limit));
      return 0;
    }
    if (min_size > 0 && n > remaining() / min_size) {
      fail(LoadError::Truncated, std::string(what) + " = " + std::to_string(n) +
                                     " elements cannot fit in the " + std::to_string(remaining()) +
                                     " bytes that remain");
      return 0;
    }
    return n;
  }
  std::string str(const char* what) {
    std::uint32_t n = count(what, 1, kMaxString);
    if (!ok()) return {};
    std::string s(data_.substr(pos_, n));
    pos_ += n;
    return s;
  }
  /// Opens the next section, which must carry `tag`.
  Reader section(const char (&tag)[5]) {
    Fail* f = fail_;
    if (!need(12, "section header")) return Reader({}, offset(), tag, f);
    std::string_view t = data_.substr(pos_, 4);
    if (t != std::string_view(tag, 4)) {
      std::string shown;
      for (char c : t) shown += (c >= 32 && c < 127) ? c : '?';
      fail(LoadError::BadSection, std::string("expected section '") + tag + "', found '" + shown + "'");
      return Reader({}, offset(), tag, f);
    }
    pos_ += 4;
    std::uint64_t len = u64("section length");
    if (!ok()) return Reader({}, offset(), tag, f);
    if (len > remaining()) {
      fail(LoadError::Truncated, std::string("section '") + tag + "' of " + std::to_string(len) +
                                     " bytes runs past the payload");
      return Reader({}, offset(), tag, f);
    }
    Reader r(data_.substr(pos_, static_cast<std::size_t>(len)), offset(), tag, f);
    pos_ += static_cast<std::size_t>(len);
    return r;
  }
  void finish() {
    if (ok() && pos_ != data_.size())
      fail(LoadError::BadSection, std::to_string(data_.size() - pos_) + " unexpected trailing bytes");
  }

 private:
  std::string_view data_;
  std::size_t base_;
  std::size_t pos_ = 0;
  std::string section_;
  Fail* fail_;
};

PlaceGeom read_place(Reader& r) {
  PlaceGeom p;
  for (double& v : p.xyz) v = r.f64("place position");
  for (double& v : p.quat) v = r.f64("place quaternion");
  p.tolerance = r.f64("place tolerance");
  p.angle_tolerance = r.f64("place angle tolerance");
  return p;
}

std::vector<std::string> read_strings(Reader& r, const char* what, std::uint32_t limit) {
  std::uint32_t n = r.count(what, 4, limit);
  std::vector<std::string> v;
  v.reserve(n);
  for (std::uint32_t i = 0; i < n && r.ok(); ++i) v.push_back(r.str(what));
  return v;
}

void parse_payload(std::string_view payload, StrategyTable& t, Fail& fail) {
  Reader top(payload, kHeaderSize, "payload", &fail);

  {  // META
    Reader r = top.section("META");
    t.scene = r.str("scene name");
    t.budget = r.f64("budget");
    t.human_moves = r.u32("human moves");
    t.algorithm = r.str("algorithm");
    t.seed = r.u64("seed");
    t.value = r.f64("value");
    std::uint8_t w = r.u8("winning flag");
    if (w > 1) r.fail(LoadError::BadValue, "winning flag is " + std::to_string(w) + ", not 0 or 1");
    t.winning = w == 1;
    std::uint32_t n = r.count("parameter count", 8);
    t.parameters.reserve(n);
    for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
      std::string k = r.str("parameter key");
      std::string v = r.str("parameter value");
      t.parameters.emplace_back(std::move(k), std::move(v));
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // NAME
    Reader r = top.section("NAME");
    t.objects = read_strings(r, "object count", kMaxObjects);
    t.object_classes.resize(t.objects.size());
    for (auto& c : t.object_classes) {
      if (!r.ok()) break;
      c = read_strings(r, "class count", 0xFFFFFFFFu);
    }
    t.locations = read_strings(r, "location count", kMaxLocations);
    t.grasps = read_strings(r, "grasp count", kMaxGrasps);
    t.atoms = read_strings(r, "atom count", kMaxAtoms);
    r.finish();
  }
  if (!top.ok()) return;
  {  // PROP
    Reader r = top.section("PROP");
    std::uint32_t n = r.count("proposition count", 9, kMaxAtoms);
    t.propositions.resize(n);
    for (auto& p : t.propositions) {
      if (!r.ok()) break;
      std::uint8_t k = r.u8("proposition kind");
      if (k > 1) r.fail(LoadError::BadValue, "proposition kind " + std::to_string(k) + " is not 0 (at) or 1 (holding)");
      p.kind = static_cast<PropKind>(k);
      p.location = r.u32("proposition location");
      std::uint32_t m = r.count("proposition object count", 4, kMaxObjects);
      p.objects.resize(m);
      for (auto& o : p.objects) o = r.u32("proposition object");
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // DFA
    Reader r = top.section("DFA ");
    t.dfa.num_states = r.count("DFA state count", 1);
    t.dfa.initial = r.u32("DFA initial state");
    t.dfa.accepting.resize(t.dfa.num_states);
    for (auto& a : t.dfa.accepting) a = r.u8("accepting flag");
    std::uint32_t ne = r.count("DFA edge count", 12);
    t.dfa.edges.resize(ne);
    for (auto& e : t.dfa.edges) {
      if (!r.ok()) break;
      e.src = r.u32("edge source");
      e.dst = r.u32("edge target");
      std::uint32_t nc = r.count("cube count", 16);
      e.cubes.resize(nc);
      for (auto& c : e.cubes) {
        c.care = r.u64("cube care");
        c.value = r.u64("cube value");
      }
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // STAT
    Reader r = top.section("STAT");
    t.initial_state = r.u32("initial state");
    const std::size_t n = t.objects.size();
    std::uint32_t ns = r.count("state count", 4 * n + 13);
    t.states.resize(ns);
    for (auto& v : t.states) {
      if (!r.ok()) break;
      v.loc.resize(n);
      for (auto& l : v.loc) l = r.u32("object location");
      std::uint8_t k = r.u8("ee kind");
      if (k > 4) r.fail(LoadError::BadValue, "ee kind " + std::to_string(k) + " is not 0..4");
      v.ee.kind = static_cast<EeKind>(k);
      v.ee.object = r.u32("ee object");
      v.ee.grasp = r.u32("ee grasp");
      v.ee.location = r.u32("ee location");
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // GEOM
    Reader r = top.section("GEOM");
    t.dof = r.count("dof", 8, kMaxDof);
    t.home.resize(t.dof);
    for (auto& v : t.home) v = r.f64("home joint");
    t.joint_tolerance = r.f64("joint tolerance");
    std::uint32_t nl = r.count("location geometry count", 72, kMaxLocations);
    t.location_geom.resize(nl);
    for (auto& p : t.location_geom) p = read_place(r);
    std::uint32_t ne = r.count("Else sample count", 72);
    t.else_samples.resize(ne);
    for (auto& p : t.else_samples) p = read_place(r);
    std::uint32_t nc = r.count("grasp configuration count", 12 + 8 * std::size_t{t.dof});
    t.grasp_configs.resize(nc);
    for (auto& c : t.grasp_configs) {
      if (!r.ok()) break;
      c.position = r.u32("configuration position");
      c.grasp = r.u32("configuration grasp");
      c.object = r.u32("configuration object");
      c.q.resize(t.dof);
      for (auto& v : c.q) v = r.f64("configuration joint");
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // IDNT
    Reader r = top.section("IDNT");
    t.scene_fingerprint = r.u64("scene fingerprint");
    t.robot_fingerprint = r.u64("robot fingerprint");
    std::uint32_t nj = r.count("joint count", 21, kMaxDof);
    t.joints.resize(nj);
    for (auto& j : t.joints) {
      if (!r.ok()) break;
      j.name = r.str("joint name");
      j.lower = r.f64("joint lower limit");
      j.upper = r.f64("joint upper limit");
      const std::uint8_t f = r.u8("joint continuous flag");
      if (f > 1) r.fail(LoadError::BadValue, "joint continuous flag not 0 or 1");
      j.continuous = f == 1;
    }
    std::uint32_t ng = r.count("grasp frame count", 88, kMaxGrasps);
    t.grasp_frames.resize(ng);
    for (auto& g : t.grasp_frames) {
      for (double& v : g.tcp.xyz) v = r.f64("grasp frame position");
      for (double& v : g.tcp.quat) v = r.f64("grasp frame quaternion");
      for (double& v : g.approach) v = r.f64("grasp approach");
      g.distance = r.f64("grasp distance");
    }
    std::uint32_t no = r.count("object shape pose count", 56, kMaxObjects);
    t.object_shape_poses.resize(no);
    for (auto& f : t.object_shape_poses) {
      for (double& v : f.xyz) v = r.f64("shape pose position");
      for (double& v : f.quat) v = r.f64("shape pose quaternion");
    }
    std::uint32_t ns = r.count("supported_by count", 4, kMaxLocations);
    t.supported_by.resize(ns);
    for (auto& sb : t.supported_by) {
      if (!r.ok()) break;
      std::uint32_t k = r.count("supporting locations", 4, kMaxLocations);
      sb.resize(k);
      for (auto& l : sb) l = r.u32("supporting location");
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // BLCK
    Reader r = top.section("BLCK");
    std::uint32_t nb = r.count("robot block count", 25);
    t.robot_blocks.resize(nb);
    for (auto& b : t.robot_blocks) {
      if (!r.ok()) break;
      const std::uint8_t p = r.u8("robot block place");
      if (p > 2) r.fail(LoadError::BadValue, "robot block place not 0, 1 or 2");
      b.place = static_cast<RobotBlock::Place>(p);
      b.location = r.u32("robot block location");
      b.grasp = r.u32("robot block grasp");
      b.held = r.u32("robot block held object");
      b.target = r.u32("robot block target");
      b.objects = r.u64("robot block objects");
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // SYMM
    Reader r = top.section("SYMM");
    std::uint32_t no = r.count("orbit count", 4);
    t.orbit_of.resize(no);
    for (auto& o : t.orbit_of) o = r.u32("orbit of an object");
    r.finish();
  }
  if (!top.ok()) return;
  {  // PATH
    Reader r = top.section("PATH");
    std::uint32_t np = r.count("path count", 4);
    t.paths.resize(np);
    for (auto& p : t.paths) {
      if (!r.ok()) break;
      // A waypoint takes 8 * dof bytes; with dof = 0 there are no waypoints at all.
      std::uint32_t nw = t.dof == 0 ? r.count("waypoint count (dof = 0)", 0, 0)
                                    : r.count("waypoint count", 8 * std::size_t{t.dof});
      p.waypoints.resize(nw);
      for (auto& w : p.waypoints) {
        if (!r.ok()) break;
        w.resize(t.dof);
        for (auto& v : w) v = r.f64("waypoint joint");
      }
    }
    r.finish();
  }
  if (!top.ok()) return;
  {  // ROWS
    Reader r = top.section("ROWS");
    std::uint32_t nr = r.count("row count", 45);
    t.rows.resize(nr);
    for (auto& row : t.rows) {
      if (!r.ok()) break;
      row.state = r.u32("row state");
      row.q = r.u32("row DFA state");
      row.h = r.u32("row human moves");
      std::uint8_t k = r.u8("action kind");
      if (k > 3) r.fail(LoadError::BadValue, "action kind " + std::to_string(k) + " is not 0..3");
      row.action.kind = static_cast<ActionKind>(k);
      row.action.object = r.u32("action object");
      row.action.grasp = r.u32("action grasp");
      row.action.location = r.u32("action location");
      row.cost = r.f64("row cost");
      row.value = r.f64("row value");
      std::uint32_t np = r.count("row path count", 4);
      row.paths.resize(np);
      for (auto& p : row.paths) p = r.u32("row path");
    }
    r.finish();
  }
  top.finish();
}

// ---------------------------------------------------------------- validation

class Check {
 public:
  bool failed() const { return error != LoadError::Ok; }
  void fail(LoadError e, std::string m) {
    if (failed()) return;
    error = e;
    message = std::move(m);
  }
  LoadError error = LoadError::Ok;
  std::string message;
};

bool finite(double d) { return std::isfinite(d); }
bool nonneg_or_inf(double d) { return !std::isnan(d) && d >= 0; }

void check_place(Check& c, const PlaceGeom& p, const std::string& what) {
  bool ok = std::all_of(p.xyz.begin(), p.xyz.end(), finite) && std::all_of(p.quat.begin(), p.quat.end(), finite);
  double norm = 0;
  for (double v : p.quat) norm += v * v;
  if (!ok || !(norm > 1e-12) || !finite(p.tolerance) || p.tolerance < 0 || !nonneg_or_inf(p.angle_tolerance))
    c.fail(LoadError::BadValue, what + ": non-finite pose, zero quaternion or negative tolerance");
}

void check_dfa(Check& c, const StrategyTable& t) {
  const Dfa& d = t.dfa;
  if (d.num_states == 0) return c.fail(LoadError::BadDfa, "the DFA has no state");
  if (d.initial >= d.num_states) return c.fail(LoadError::BadIndex, "DFA initial state out of range");
  if (d.accepting.size() != d.num_states) return c.fail(LoadError::BadCount, "DFA accepting flags: wrong count");
  for (auto a : d.accepting)
    if (a > 1) return c.fail(LoadError::BadValue, "DFA accepting flag not 0 or 1");
  const std::uint32_t na = static_cast<std::uint32_t>(t.atoms.size());
  const std::uint64_t mask = na >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << na) - 1;
  std::vector<std::size_t> begin(std::size_t{d.num_states} + 1, 0);
  for (std::size_t i = 0; i < d.edges.size(); ++i) {
    const DfaEdge& e = d.edges[i];
    if (e.src >= d.num_states || e.dst >= d.num_states)
      return c.fail(LoadError::BadIndex, "DFA edge " + std::to_string(i) + ": state out of range");
    if (i > 0) {
      const DfaEdge& p = d.edges[i - 1];
      if (std::pair(p.src, p.dst) >= std::pair(e.src, e.dst))
        return c.fail(LoadError::BadDfa, "DFA edges not sorted by (src, dst) or duplicated at edge " + std::to_string(i));
    }
    if (e.cubes.empty()) return c.fail(LoadError::BadDfa, "DFA edge " + std::to_string(i) + " has no cube");
    for (const Cube& q : e.cubes)
      if ((q.value & ~q.care) != 0 || (q.care & ~mask) != 0)
        return c.fail(LoadError::BadDfa, "DFA edge " + std::to_string(i) + ": cube with bits outside its care set or the atoms");
    ++begin[e.src + 1];
  }
  for (std::size_t q = 0; q < d.num_states; ++q) begin[q + 1] += begin[q];
  for (std::uint32_t q = 0; q < d.num_states; ++q) {
    const std::size_t b = begin[q], e = begin[q + 1];
    if (b == e) return c.fail(LoadError::BadDfa, "DFA state " + std::to_string(q) + " has no outgoing edge");
    if (na <= kExhaustiveAtoms) {
      for (std::uint64_t letter = 0; letter <= mask; ++letter) {
        int hits = 0;
        for (std::size_t i = b; i < e; ++i)
          for (const Cube& cu : d.edges[i].cubes)
            if ((letter & cu.care) == cu.value) {
              ++hits;
              break;
            }
        if (hits != 1)
          return c.fail(LoadError::BadDfa, "DFA state " + std::to_string(q) + ": letter " + std::to_string(letter) +
                                               (hits == 0 ? " has no edge" : " has several edges"));
      }
    } else {
      std::vector<std::pair<Cube, std::size_t>> cubes;
      for (std::size_t i = b; i < e; ++i)
        for (const Cube& cu : d.edges[i].cubes) {
          if (cubes.size() >= kMaxCubesPerState)
            return c.fail(LoadError::BadCount, "DFA state " + std::to_string(q) + " has more than " +
                                                   std::to_string(kMaxCubesPerState) + " cubes");
          cubes.emplace_back(cu, i);
        }
      for (std::size_t x = 0; x < cubes.size(); ++x)
        for (std::size_t y = x + 1; y < cubes.size(); ++y) {
          const Cube &a = cubes[x].first, &bb = cubes[y].first;
          if (cubes[x].second != cubes[y].second && ((a.value ^ bb.value) & a.care & bb.care) == 0)
            return c.fail(LoadError::BadDfa, "DFA state " + std::to_string(q) + ": two edges share a letter");
        }
    }
  }
}

bool state_valid(const StrategyTable& t, const AbstractState& v, std::string* why) {
  const std::uint32_t L = static_cast<std::uint32_t>(t.locations.size());
  const std::uint32_t G = static_cast<std::uint32_t>(t.grasps.size());
  const std::uint32_t n = static_cast<std::uint32_t>(t.objects.size());
  if (v.loc.size() != n) return *why = "wrong number of object locations", false;
  int held = -1;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t l = v.loc[i];
    if (l >= L + 1 + G) return *why = "object location code out of range", false;
    if (l < L) {  // no allocation: the executive checks states on its hot path
      for (std::uint32_t j = 0; j < i; ++j)
        if (v.loc[j] == l) return *why = "two objects at one location", false;
    } else if (l > L) {
      if (held >= 0) return *why = "two objects in the hand", false;
      held = static_cast<int>(i);
    }
  }
  const Ee& e = v.ee;
  switch (e.kind) {
    case EeKind::Home:
      if (held >= 0) return *why = "ee HOME while holding", false;
      if (e.object || e.grasp || e.location) return *why = "unused ee fields not 0", false;
      return true;
    case EeKind::At:
      if (held >= 0) return *why = "ee AT while holding", false;
      if (e.object >= n || e.grasp >= G) return *why = "ee AT index out of range", false;
      if (e.location) return *why = "unused ee fields not 0", false;
      return true;
    case EeKind::Else:  // holding; with the hand empty only as an observation (no configuration)
      if (e.object || e.grasp || e.location) return *why = "unused ee fields not 0", false;
      return true;
    case EeKind::Hover:
      if (held >= 0) return *why = "ee HOVER while holding", false;
      if (e.location > L || e.grasp >= G) return *why = "ee HOVER index out of range", false;
      if (e.object) return *why = "unused ee fields not 0", false;
      return true;
    case EeKind::Location:
      if (held < 0) return *why = "ee at a location with the hand empty", false;
      if (e.location >= L) return *why = "ee location out of range", false;
      if (e.object || e.grasp) return *why = "unused ee fields not 0", false;
      return true;
  }
  return *why = "bad ee kind", false;
}

// Whether `a` is enabled in `v` (docs/semantics.md "Robot actions"), with canonical fields.
bool action_enabled(const StrategyTable& t, const AbstractState& v, const Action& a, const char** why) {
  const std::uint32_t L = static_cast<std::uint32_t>(t.locations.size());
  const std::uint32_t G = static_cast<std::uint32_t>(t.grasps.size());
  const std::uint32_t n = static_cast<std::uint32_t>(t.objects.size());
  if (a.object >= n || a.grasp >= G) return *why = "action object or grasp out of range", false;
  int held = -1;
  for (std::uint32_t i = 0; i < n; ++i)
    if (v.loc[i] > L) held = static_cast<int>(i);
  switch (a.kind) {
    case ActionKind::Transit:
      if (held >= 0) return *why = "transit while holding", false;
      if (a.location != 0) return *why = "transit with a location field", false;
      if (v.ee == Ee::at(a.object, a.grasp)) return *why = "transit to where the hand is", false;
      return true;
    case ActionKind::Grab:
      if (held >= 0) return *why = "grab while holding", false;
      if (a.location != 0) return *why = "grab with a location field", false;
      if (v.ee != Ee::at(a.object, a.grasp)) return *why = "grab not at the pre-grasp of its object", false;
      return true;
    case ActionKind::Transfer:
      if (held != static_cast<int>(a.object) || v.loc[a.object] != L + 1 + a.grasp)
        return *why = "transfer of an object not held with that grasp", false;
      if (a.location >= L) return *why = "transfer location out of range", false;
      if (v.ee == Ee::at_location(a.location)) return *why = "transfer to where the hand is", false;
      return true;
    case ActionKind::Drop:
      if (held != static_cast<int>(a.object) || v.loc[a.object] != L + 1 + a.grasp)
        return *why = "drop of an object not held with that grasp", false;
      if (a.location >= L || v.ee != Ee::at_location(a.location)) return *why = "drop not at its location", false;
      for (std::uint32_t i = 0; i < n; ++i)
        if (v.loc[i] == a.location) return *why = "drop at an occupied location", false;
      return true;
  }
  return *why = "bad action kind", false;
}

bool unique_names(const std::vector<std::string>& v) {
  std::vector<std::string> s = v;
  std::sort(s.begin(), s.end());
  return std::adjacent_find(s.begin(), s.end()) == s.end();
}

}  // namespace

// Exposed to executive.cpp (declared there).
bool detail_action_enabled(const StrategyTable& t, const AbstractState& v, const Action& a) {
  const char* why = nullptr;  // no allocation: on the executive's hot path
  return v.loc.size() == t.objects.size() && action_enabled(t, v, a, &why);
}
bool detail_state_valid(const StrategyTable& t, const AbstractState& v, std::string* why) {
  if (why) return state_valid(t, v, why);
  std::string ignored;  // empty: allocates only when the state is invalid (a long literal)
  return state_valid(t, v, &ignored);
}

std::uint64_t fingerprint(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

const char* to_string(LoadError e) {
  switch (e) {
    case LoadError::Ok: return "ok";
    case LoadError::Io: return "cannot read file";
    case LoadError::TooShort: return "file too short";
    case LoadError::BadMagic: return "not a .rstrat file";
    case LoadError::UnsupportedVersion: return "unsupported format version";
    case LoadError::BadLength: return "bad payload length";
    case LoadError::BadChecksum: return "bad checksum";
    case LoadError::Truncated: return "truncated";
    case LoadError::BadSection: return "bad section";
    case LoadError::BadCount: return "bad count";
    case LoadError::BadIndex: return "index out of range";
    case LoadError::BadValue: return "bad value";
    case LoadError::BadDfa: return "bad DFA";
    case LoadError::BadState: return "bad abstract state";
    case LoadError::BadRow: return "bad row";
  }
  return "unknown error";
}

std::string write_table(const StrategyTable& t) {
  Writer w;
  w.begin("META");
  w.str(t.scene);
  w.f64(t.budget);
  w.u32(t.human_moves);
  w.str(t.algorithm);
  w.u64(t.seed);
  w.f64(t.value);
  w.u8(t.winning ? 1 : 0);
  w.count(t.parameters.size());
  for (const auto& [k, v] : t.parameters) {
    w.str(k);
    w.str(v);
  }
  w.end();

  w.begin("NAME");
  w.count(t.objects.size());
  for (const auto& s : t.objects) w.str(s);
  for (std::size_t i = 0; i < t.objects.size(); ++i) {
    const auto* cls = i < t.object_classes.size() ? &t.object_classes[i] : nullptr;
    w.count(cls ? cls->size() : 0);
    if (cls)
      for (const auto& s : *cls) w.str(s);
  }
  for (const auto* v : {&t.locations, &t.grasps, &t.atoms}) {
    w.count(v->size());
    for (const auto& s : *v) w.str(s);
  }
  w.end();

  w.begin("PROP");
  w.count(t.propositions.size());
  for (const auto& p : t.propositions) {
    w.u8(static_cast<std::uint8_t>(p.kind));
    w.u32(p.location);
    w.count(p.objects.size());
    for (auto o : p.objects) w.u32(o);
  }
  w.end();

  w.begin("DFA ");
  w.u32(t.dfa.num_states);
  w.u32(t.dfa.initial);
  for (std::uint32_t q = 0; q < t.dfa.num_states; ++q) w.u8(q < t.dfa.accepting.size() ? t.dfa.accepting[q] : 0);
  w.count(t.dfa.edges.size());
  for (const auto& e : t.dfa.edges) {
    w.u32(e.src);
    w.u32(e.dst);
    w.count(e.cubes.size());
    for (const auto& c : e.cubes) {
      w.u64(c.care);
      w.u64(c.value);
    }
  }
  w.end();

  w.begin("STAT");
  w.u32(t.initial_state);
  w.count(t.states.size());
  for (const auto& v : t.states) {
    for (std::size_t i = 0; i < t.objects.size(); ++i) w.u32(i < v.loc.size() ? v.loc[i] : 0);
    w.u8(static_cast<std::uint8_t>(v.ee.kind));
    w.u32(v.ee.object);
    w.u32(v.ee.grasp);
    w.u32(v.ee.location);
  }
  w.end();

  w.begin("GEOM");
  w.u32(t.dof);
  for (std::uint32_t j = 0; j < t.dof; ++j) w.f64(j < t.home.size() ? t.home[j] : 0.0);
  w.f64(t.joint_tolerance);
  w.count(t.location_geom.size());
  for (const auto& p : t.location_geom) write_place(w, p);
  w.count(t.else_samples.size());
  for (const auto& p : t.else_samples) write_place(w, p);
  w.count(t.grasp_configs.size());
  for (const auto& c : t.grasp_configs) {
    w.u32(c.position);
    w.u32(c.grasp);
    w.u32(c.object);
    for (std::uint32_t j = 0; j < t.dof; ++j) w.f64(j < c.q.size() ? c.q[j] : 0.0);
  }
  w.end();

  w.begin("IDNT");
  w.u64(t.scene_fingerprint);
  w.u64(t.robot_fingerprint);
  w.count(t.joints.size());
  for (const auto& j : t.joints) {
    w.str(j.name);
    w.f64(j.lower);
    w.f64(j.upper);
    w.u8(j.continuous ? 1 : 0);
  }
  w.count(t.grasp_frames.size());
  for (const auto& g : t.grasp_frames) {
    for (double v : g.tcp.xyz) w.f64(v);
    for (double v : g.tcp.quat) w.f64(v);
    for (double v : g.approach) w.f64(v);
    w.f64(g.distance);
  }
  w.count(t.object_shape_poses.size());
  for (const auto& f : t.object_shape_poses) {
    for (double v : f.xyz) w.f64(v);
    for (double v : f.quat) w.f64(v);
  }
  w.count(t.supported_by.size());
  for (const auto& sb : t.supported_by) {
    w.count(sb.size());
    for (std::uint32_t l : sb) w.u32(l);
  }
  w.end();

  w.begin("BLCK");
  w.count(t.robot_blocks.size());
  for (const auto& b : t.robot_blocks) {
    w.u8(static_cast<std::uint8_t>(b.place));
    w.u32(b.location);
    w.u32(b.grasp);
    w.u32(b.held);
    w.u32(b.target);
    w.u64(b.objects);
  }
  w.end();

  w.begin("SYMM");
  w.count(t.orbit_of.size());
  for (std::uint32_t o : t.orbit_of) w.u32(o);
  w.end();

  w.begin("PATH");
  w.count(t.paths.size());
  for (const auto& p : t.paths) {
    w.count(p.waypoints.size());
    for (const auto& wp : p.waypoints)
      for (std::uint32_t j = 0; j < t.dof; ++j) w.f64(j < wp.size() ? wp[j] : 0.0);
  }
  w.end();

  w.begin("ROWS");
  w.count(t.rows.size());
  for (const auto& r : t.rows) {
    w.u32(r.state);
    w.u32(r.q);
    w.u32(r.h);
    w.u8(static_cast<std::uint8_t>(r.action.kind));
    w.u32(r.action.object);
    w.u32(r.action.grasp);
    w.u32(r.action.location);
    w.f64(r.cost);
    w.f64(r.value);
    w.count(r.paths.size());
    for (auto p : r.paths) w.u32(p);
  }
  w.end();

  const std::string payload = std::move(w.bytes());
  Writer h;
  for (unsigned char c : kMagic) h.u8(c);
  h.u32(kFormatVersion);
  h.u32(crc32(payload));
  h.u64(payload.size());
  std::string out = std::move(h.bytes());
  out += payload;
  return out;
}

std::pair<LoadError, std::string> validate_table(const StrategyTable& t) {
  Check c;
  const std::size_t n = t.objects.size(), L = t.locations.size(), G = t.grasps.size();
  // header
  if (!finite(t.budget) || t.budget < 0) c.fail(LoadError::BadValue, "budget is not a finite number >= 0");
  if (!nonneg_or_inf(t.value)) c.fail(LoadError::BadValue, "value E_p is NaN or negative");
  if (!c.failed() && t.winning != (t.value <= t.budget))
    c.fail(LoadError::BadValue, "winning flag disagrees with E_p <= E");
  // names
  if (n > kMaxObjects || L > kMaxLocations || G > kMaxGrasps || t.atoms.size() > kMaxAtoms)
    c.fail(LoadError::BadCount, "too many objects, locations, grasps or atoms");
  if (t.object_classes.size() != n) c.fail(LoadError::BadCount, "object classes: not one list per object");
  if (!unique_names(t.objects) || !unique_names(t.locations) || !unique_names(t.grasps) || !unique_names(t.atoms))
    c.fail(LoadError::BadValue, "duplicated object, location, grasp or atom name");
  if (c.failed()) return {c.error, c.message};
  // propositions
  if (t.propositions.size() != t.atoms.size())
    c.fail(LoadError::BadCount, "not one proposition per DFA atom");
  for (std::size_t i = 0; i < t.propositions.size() && !c.failed(); ++i) {
    const Proposition& p = t.propositions[i];
    const std::string what = "proposition " + std::to_string(i);
    if (p.objects.empty()) c.fail(LoadError::BadCount, what + " covers no object");
    for (std::size_t j = 0; j < p.objects.size(); ++j) {
      if (p.objects[j] >= n) c.fail(LoadError::BadIndex, what + ": object out of range");
      else if (j > 0 && p.objects[j - 1] >= p.objects[j]) c.fail(LoadError::BadValue, what + ": objects not sorted and unique");
    }
    switch (p.kind) {
      case PropKind::At:
        if (p.location > L) c.fail(LoadError::BadIndex, what + ": location out of range");
        break;
      case PropKind::Holding:
        if (p.location != 0) c.fail(LoadError::BadValue, what + ": holding with a location");
        break;
    }
  }
  if (c.failed()) return {c.error, c.message};
  check_dfa(c, t);
  if (c.failed()) return {c.error, c.message};
  // states
  if (t.states.empty()) return {LoadError::BadCount, "no abstract state"};
  if (t.initial_state >= t.states.size()) return {LoadError::BadIndex, "initial state out of range"};
  for (std::size_t s = 0; s < t.states.size(); ++s) {
    std::string why;
    if (!state_valid(t, t.states[s], &why))
      return {t.states[s].loc.size() != n ? LoadError::BadCount : LoadError::BadState,
              "abstract state " + std::to_string(s) + ": " + why};
    if (t.states[s].ee.kind == EeKind::Else &&
        std::none_of(t.states[s].loc.begin(), t.states[s].loc.end(), [&](std::uint32_t l) { return l > L; }))
      return {LoadError::BadState, "abstract state " + std::to_string(s) + ": ee ELSE with the hand empty (a free hand is HOME, AT or HOVER)"};
  }
  {
    const AbstractState& v0 = t.states[t.initial_state];
    if (v0.ee != Ee::home() || std::any_of(v0.loc.begin(), v0.loc.end(), [&](std::uint32_t l) { return l > L; }))
      return {LoadError::BadState, "the initial state must have the hand empty at HOME"};
    std::vector<std::size_t> order(t.states.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return t.states[a] < t.states[b]; });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (t.states[order[i - 1]] == t.states[order[i]])
        return {LoadError::BadState, "abstract states " + std::to_string(order[i - 1]) + " and " +
                                         std::to_string(order[i]) + " are equal"};
  }
  // geometry
  if (t.dof > kMaxDof) return {LoadError::BadCount, "dof exceeds the limit"};
  if (t.home.size() != t.dof) return {LoadError::BadCount, "home configuration: not dof values"};
  if (!std::all_of(t.home.begin(), t.home.end(), finite)) return {LoadError::BadValue, "home configuration not finite"};
  if (!finite(t.joint_tolerance) || t.joint_tolerance < 0) return {LoadError::BadValue, "joint tolerance not finite >= 0"};
  if (t.location_geom.size() != L) return {LoadError::BadCount, "location geometry: not one per location"};
  for (std::size_t i = 0; i < L; ++i) check_place(c, t.location_geom[i], "location " + std::to_string(i));
  for (std::size_t i = 0; i < t.else_samples.size(); ++i) check_place(c, t.else_samples[i], "Else sample " + std::to_string(i));
  if (c.failed()) return {c.error, c.message};
  for (std::size_t i = 0; i < t.grasp_configs.size(); ++i) {
    const GraspConfig& g = t.grasp_configs[i];
    const std::string what = "grasp configuration " + std::to_string(i);
    if (g.position >= L + t.else_samples.size() || g.grasp >= G || (g.object >= n && g.object != kAnyObject))
      return {LoadError::BadIndex, what + ": position, grasp or object out of range"};
    if (g.q.size() != t.dof) return {LoadError::BadCount, what + ": not dof values"};
    if (!std::all_of(g.q.begin(), g.q.end(), finite)) return {LoadError::BadValue, what + ": not finite"};
    if (i > 0) {
      const GraspConfig& p = t.grasp_configs[i - 1];
      if (std::tuple(p.position, p.grasp, p.object) >= std::tuple(g.position, g.grasp, g.object))
        return {LoadError::BadValue, what + ": not sorted by (position, grasp, object) or duplicated"};
    }
  }
  // identity and execution
  if (!t.joints.empty()) {
    if (t.joints.size() != t.dof) return {LoadError::BadCount, "joints: not one per dof"};
    for (std::size_t j = 0; j < t.joints.size(); ++j) {
      const JointInfo& ji = t.joints[j];
      const std::string what = "joint " + std::to_string(j);
      if (ji.name.empty()) return {LoadError::BadValue, what + ": empty name"};
      for (std::size_t k = 0; k < j; ++k)
        if (t.joints[k].name == ji.name) return {LoadError::BadValue, what + ": duplicate name " + ji.name};
      if (!finite(ji.lower) || !finite(ji.upper) || ji.lower > ji.upper)
        return {LoadError::BadValue, what + ": limits not finite with lower <= upper"};
    }
  }
  auto unit_quat = [&](const std::array<double, 4>& q) {
    if (!std::all_of(q.begin(), q.end(), finite)) return false;
    return q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3] > 0;
  };
  if (!t.grasp_frames.empty()) {
    if (t.grasp_frames.size() != G) return {LoadError::BadCount, "grasp frames: not one per grasp"};
    for (std::size_t g = 0; g < G; ++g) {
      const GraspFrame& f = t.grasp_frames[g];
      const std::string what = "grasp frame " + std::to_string(g);
      if (!std::all_of(f.tcp.xyz.begin(), f.tcp.xyz.end(), finite) || !unit_quat(f.tcp.quat))
        return {LoadError::BadValue, what + ": pose not finite or zero quaternion"};
      const double an = f.approach[0] * f.approach[0] + f.approach[1] * f.approach[1] + f.approach[2] * f.approach[2];
      if (!std::all_of(f.approach.begin(), f.approach.end(), finite) || an == 0)
        return {LoadError::BadValue, what + ": approach not finite and non-zero"};
      if (!finite(f.distance) || f.distance < 0) return {LoadError::BadValue, what + ": distance not finite >= 0"};
    }
  }
  if (!t.object_shape_poses.empty()) {
    if (t.object_shape_poses.size() != n) return {LoadError::BadCount, "object shape poses: not one per object"};
    for (std::size_t i = 0; i < n; ++i) {
      const Frame& f = t.object_shape_poses[i];
      if (!std::all_of(f.xyz.begin(), f.xyz.end(), finite) || !unit_quat(f.quat))
        return {LoadError::BadValue, "object shape pose " + std::to_string(i) + ": not finite or zero quaternion"};
    }
  }
  if (!t.supported_by.empty()) {
    if (t.supported_by.size() != L) return {LoadError::BadCount, "supported_by: not one list per location"};
    for (std::size_t l = 0; l < L; ++l) {
      const auto& sb = t.supported_by[l];
      for (std::size_t k = 0; k < sb.size(); ++k) {
        if (sb[k] >= L || sb[k] == l)
          return {LoadError::BadIndex, "supported_by of location " + std::to_string(l) + ": index out of range or itself"};
        if (k > 0 && sb[k - 1] >= sb[k])
          return {LoadError::BadValue, "supported_by of location " + std::to_string(l) + ": not sorted or duplicated"};
      }
    }
  }
  // robot blocks
  for (std::size_t i = 0; i < t.robot_blocks.size(); ++i) {
    const RobotBlock& b = t.robot_blocks[i];
    const std::string what = "robot block " + std::to_string(i);
    if (b.place > RobotBlock::Place::PrePlace) return {LoadError::BadValue, what + ": place not 0, 1 or 2"};
    const bool home = b.place == RobotBlock::Place::Home;
    const bool pre_place = b.place == RobotBlock::Place::PrePlace;
    if (home ? (b.location != 0 || b.grasp != 0) : (b.location >= L || b.grasp >= G))
      return {LoadError::BadIndex, what + ": location or grasp out of range (or not 0 at home)"};
    if (pre_place ? b.held >= n : b.held != 0) return {LoadError::BadIndex, what + ": held object out of range (or not 0)"};
    if (b.target >= L) return {LoadError::BadIndex, what + ": target location out of range"};
    if (b.objects == 0 || (n < 64 && (b.objects >> n) != 0))
      return {LoadError::BadValue, what + ": object mask empty or naming objects beyond n"};
    if (i > 0) {
      const RobotBlock& a = t.robot_blocks[i - 1];
      if (std::tie(a.place, a.location, a.grasp, a.held, a.target) >= std::tie(b.place, b.location, b.grasp, b.held, b.target))
        return {LoadError::BadValue, what + ": not sorted by (place, location, grasp, held, target) or duplicated"};
    }
  }
  // interchangeable objects (docs/semantics.md "Symmetry"): the orbits must be ones the
  // table itself cannot tell apart, or canonical rows would answer for states they do not mean
  Symmetry sym;
  if (!t.orbit_of.empty()) {
    if (t.orbit_of.size() != n) return {LoadError::BadCount, "orbits: not one per object"};
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t o = t.orbit_of[i];
      if (o > i || t.orbit_of[o] != o)
        return {LoadError::BadIndex, "orbit of object " + std::to_string(i) +
                                         ": not the smallest index of its orbit (orbit id <= object index, and the id's own orbit)"};
    }
    auto same_in_orbits = [&](std::uint64_t mask) {
      for (std::size_t i = 0; i < n && i < 64; ++i)
        if (((mask >> i) & 1u) != ((mask >> t.orbit_of[i]) & 1u)) return false;
      return true;
    };
    for (std::size_t a = 0; a < t.propositions.size(); ++a) {
      std::vector<char> covered(n, 0);
      for (std::uint32_t o : t.propositions[a].objects) covered[o] = 1;
      for (std::size_t i = 0; i < n; ++i)
        if (covered[i] != covered[t.orbit_of[i]])
          return {LoadError::BadValue, "orbits: proposition " + std::to_string(a) + " (" + t.atoms[a] +
                                           ") covers part of the orbit of object " + std::to_string(t.orbit_of[i])};
    }
    for (std::size_t i = 0; i < t.object_shape_poses.size(); ++i) {
      const Frame& f = t.object_shape_poses[i];
      const Frame& g = t.object_shape_poses[t.orbit_of[i]];
      if (f.xyz != g.xyz || f.quat != g.quat)
        return {LoadError::BadValue, "orbits: object " + std::to_string(i) + " has another shape pose than its orbit's"};
    }
    for (const GraspConfig& g : t.grasp_configs)
      if (g.object != kAnyObject && t.orbit_of[g.object] != g.object)
        return {LoadError::BadValue, "orbits: a grasp configuration for object " + std::to_string(g.object) +
                                         " only, which its orbit shares"};
    for (std::size_t i = 0; i < t.robot_blocks.size(); ++i) {
      const RobotBlock& b = t.robot_blocks[i];
      if (!same_in_orbits(b.objects))
        return {LoadError::BadValue, "orbits: robot block " + std::to_string(i) + " tells objects of one orbit apart"};
      if (b.place != RobotBlock::Place::PrePlace) continue;
      RobotBlock rep = b;
      rep.held = t.orbit_of[b.held];
      const auto it = std::lower_bound(t.robot_blocks.begin(), t.robot_blocks.end(), rep,
                                       [](const RobotBlock& x, const RobotBlock& y) {
                                         return std::tie(x.place, x.location, x.grasp, x.held, x.target) <
                                                std::tie(y.place, y.location, y.grasp, y.held, y.target);
                                       });
      if (it == t.robot_blocks.end() || *it != rep)
        return {LoadError::BadValue, "orbits: robot block " + std::to_string(i) + " holding object " +
                                         std::to_string(b.held) + " differs from the block holding its orbit's first object"};
    }
    if (!t.robot_blocks.empty()) {  // and every member holds what the first member holds
      for (const RobotBlock& b : t.robot_blocks) {
        if (b.place != RobotBlock::Place::PrePlace || t.orbit_of[b.held] != b.held) continue;
        for (std::size_t j = b.held + 1; j < n; ++j) {
          if (t.orbit_of[j] != b.held) continue;
          RobotBlock m = b;
          m.held = static_cast<std::uint32_t>(j);
          if (!std::binary_search(t.robot_blocks.begin(), t.robot_blocks.end(), m))
            return {LoadError::BadValue, "orbits: no robot block holding object " + std::to_string(j) +
                                             " where its orbit's first object has one"};
        }
      }
    }
    sym = Symmetry(t);
  }
  // paths
  for (std::size_t i = 0; i < t.paths.size(); ++i)
    for (const auto& w : t.paths[i].waypoints) {
      if (w.size() != t.dof) return {LoadError::BadCount, "path " + std::to_string(i) + ": waypoint not dof values"};
      if (!std::all_of(w.begin(), w.end(), finite)) return {LoadError::BadValue, "path " + std::to_string(i) + ": not finite"};
    }
  // rows
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const Row& r = t.rows[i];
    const std::string what = "row " + std::to_string(i);
    if (r.state >= t.states.size() || r.q >= t.dfa.num_states || r.h > t.human_moves)
      return {LoadError::BadIndex, what + ": state, DFA state or h out of range"};
    if (i > 0) {
      const Row& p = t.rows[i - 1];
      if (std::tuple(p.state, p.q, p.h) >= std::tuple(r.state, r.q, r.h))
        return {LoadError::BadRow, what + ": rows not sorted by (state, q, h) or duplicated"};
    }
    if (const char* wa = nullptr; !action_enabled(t, t.states[r.state], r.action, &wa))
      return {LoadError::BadRow, what + ": " + wa};
    if ((i == 0 || t.rows[i - 1].state != r.state) && !sym.is_canonical(t.states[r.state]))
      return {LoadError::BadRow, what + ": its state is not in canonical form (the table has orbits, section SYMM)"};
    if (!finite(r.cost) || r.cost < 0) return {LoadError::BadValue, what + ": cost not finite >= 0"};
    if (!nonneg_or_inf(r.value)) return {LoadError::BadValue, what + ": value NaN or negative"};
    for (auto p : r.paths)
      if (p >= t.paths.size()) return {LoadError::BadIndex, what + ": path index out of range"};
  }
  return {LoadError::Ok, {}};
}

LoadResult load_table(std::string_view bytes) {
  LoadResult res;
  auto fail = [&](LoadError e, std::string m) {
    res.error = e;
    res.message = std::move(m);
    res.table = {};
    return std::move(res);
  };
  if (bytes.size() < kHeaderSize)
    return fail(LoadError::TooShort, std::to_string(bytes.size()) + " bytes, shorter than the 24-byte header");
  if (std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0)
    return fail(LoadError::BadMagic, "the first 8 bytes are not the .rstrat magic");
  Fail hf;
  Reader h(bytes.substr(0, kHeaderSize), 0, "header", &hf);
  for (std::size_t i = 0; i < kMagic.size(); ++i) h.u8("magic");
  const std::uint32_t version = h.u32("version");
  const std::uint32_t crc = h.u32("checksum");
  const std::uint64_t len = h.u64("payload length");
  if (version < kFormatVersion)  // docs/runtime.md "Versioning": older tables are rewritten by the compiler
    return fail(LoadError::UnsupportedVersion,
                "format version " + std::to_string(version) + " is older than the version " +
                    std::to_string(kFormatVersion) +
                    " this runtime reads: rewrite the table by compiling its scene again with this release "
                    "(rsc compile SCENE.rscene -o DIR)");
  if (version > kFormatVersion)
    return fail(LoadError::UnsupportedVersion,
                "format version " + std::to_string(version) + " is newer than the version " +
                    std::to_string(kFormatVersion) +
                    " this runtime reads: update the runtime to the release of the rsc that compiled the table, "
                    "or compile the scene with this release (rsc compile SCENE.rscene -o DIR)");
  if (len != bytes.size() - kHeaderSize)
    return fail(LoadError::BadLength, "header says " + std::to_string(len) + " payload bytes, the file has " +
                                          std::to_string(bytes.size() - kHeaderSize));
  const std::string_view payload = bytes.substr(kHeaderSize);
  const std::uint32_t actual = crc32(payload);
  if (actual != crc) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "payload CRC-32 is %08x, the header says %08x", actual, crc);
    return fail(LoadError::BadChecksum, buf);
  }
  Fail f;
  parse_payload(payload, res.table, f);
  if (f.error != LoadError::Ok) return fail(f.error, f.message);
  auto [e, m] = validate_table(res.table);
  if (e != LoadError::Ok) return fail(e, m);
  return res;
}

LoadResult load_table_file(const std::string& path) {
  LoadResult res;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    res.error = LoadError::Io;
    res.message = "cannot open '" + path + "'";
    return res;
  }
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0 || size > (std::streamoff{1} << 30)) {
    res.error = LoadError::Io;
    res.message = size < 0 ? "cannot read '" + path + "'" : "'" + path + "' is larger than 1 GiB";
    return res;
  }
  in.seekg(0, std::ios::beg);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  if (size > 0 && !in.read(bytes.data(), size)) {
    res.error = LoadError::Io;
    res.message = "cannot read '" + path + "'";
    return res;
  }
  res = load_table(bytes);
  if (!res.ok()) res.message = path + ": " + res.message;
  return res;
}

}  // namespace rsc::rt
