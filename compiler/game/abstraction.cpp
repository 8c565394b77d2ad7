// Abstraction IR (paper Sec. IV-A/B, Algorithm 1) with GetCost (Algorithms 2/3, Sec. IV-C).
#include "compiler/game/abstraction.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <memory>

namespace rsc {

namespace {

constexpr int kMaxObjects = 64;
constexpr int kMaxLocations = 64;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string strip_spaces(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c != ' ' && c != '\t') out.push_back(c);
  }
  return out;
}

// Saturating arithmetic for the state count.
std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}
std::uint64_t sat_add(std::uint64_t a, std::uint64_t b) {
  return a > std::numeric_limits<std::uint64_t>::max() - b ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

}  // namespace

struct Abstraction::Raw {
  std::array<int, kMaxObjects> loc{};
  int ee = 0;
  int held = -1;        // object in the hand, or -1
  int held_grasp = -1;
  std::array<int, kMaxLocations> occ{};  // object at location l, or -1
  int else_count = 0;
};

std::optional<Abstraction> Abstraction::build(const Scene& scene, const Costmap& costmap, const Dfa& dfa,
                                              Diagnostics& diags) {
  Abstraction abs(scene, costmap, dfa, diags);
  if (!abs.ok_) return std::nullopt;
  return abs;
}

std::optional<Abstraction> Abstraction::build(const Scene& scene, const Costmap& costmap, const Dfa& dfa) {
  Diagnostics discarded;
  return build(scene, costmap, dfa, discarded);
}

bool Abstraction::supports_hold(const Raw& r, int object, int new_loc) const {
  if (!has_supports_) return true;
  auto occupied = [&](int l) {
    int o = r.occ[static_cast<std::size_t>(l)];
    if (o == object) return new_loc == l;  // the moving object leaves (or stays at) l
    return o != -1 || (new_loc == l && object >= 0);
  };
  for (int l = 0; l < m_; ++l) {
    if (!occupied(l)) continue;
    for (int sup : scene_->locations[static_cast<std::size_t>(l)].supported_by)
      if (!occupied(sup)) return false;
  }
  return true;
}

Abstraction::Abstraction(const Scene& scene, const Costmap& costmap, const Dfa& dfa, Diagnostics& diags)
    : scene_(&scene), costmap_(&costmap), dfa_(&dfa) {
  n_ = static_cast<int>(scene.objects.size());
  m_ = static_cast<int>(scene.locations.size());
  g_ = static_cast<int>(scene.grasps.size());
  p_ = static_cast<int>(costmap.num_positions);
  for (const Location& l : scene.locations) has_supports_ = has_supports_ || !l.supported_by.empty();
  const SrcLoc where{scene.path, 0, 0};
  bool bad = false;
  if (n_ > kMaxObjects || m_ > kMaxLocations) {
    diags.error(where, "abstraction: at most 64 objects and 64 locations are supported (scene has " +
                           std::to_string(n_) + " objects, " + std::to_string(m_) + " locations)");
    bad = true;
  }
  if (static_cast<int>(costmap.num_locations) != m_ || static_cast<int>(costmap.num_grasps) != g_ || p_ < m_ ||
      costmap.grasp_ok.size() != static_cast<std::size_t>(n_) * p_ * g_ ||
      costmap.place_ok.size() != static_cast<std::size_t>(n_) * p_ * g_ ||
      costmap.rules.size() != costmap.roadmaps.size() * costmap.endpoints() * costmap.endpoints() ||
      costmap.object_shape.size() != static_cast<std::size_t>(n_) || costmap.roadmaps.empty()) {
    diags.error(where, "abstraction: the costmap does not match the scene (locations, grasps, objects or table sizes)");
    bad = true;
  }
  if (bad) return;
  loc_radix_ = static_cast<std::uint64_t>(m_ + 1 + g_);
  hover_base_ = 2 + m_ + n_ * g_;
  ee_radix_ = static_cast<std::uint64_t>(hover_base_ + (m_ + 1) * g_);
  // The largest code must fit in 64 bits.
  long double span = static_cast<long double>(ee_radix_);
  for (int i = 0; i < n_; ++i) span *= static_cast<long double>(loc_radix_);
  if (span > static_cast<long double>(std::numeric_limits<std::uint64_t>::max())) {
    diags.error(where, "abstraction: the state space (" + std::to_string(n_) + " objects, " + std::to_string(m_) +
                           " locations, " + std::to_string(g_) + " grasps) does not fit 64-bit state codes",
                "reduce the number of objects");
    return;
  }
  loc_pow_.assign(n_, 0);
  for (int i = 0; i < n_; ++i) loc_pow_[i] = i == 0 ? ee_radix_ : loc_pow_[i - 1] * loc_radix_;
  applies_.assign(static_cast<std::size_t>(n_) * g_, 0);
  for (int i = 0; i < n_; ++i) {
    const Object& o = scene.objects[i];
    for (int g = 0; g < g_; ++g) {
      const Grasp& gr = scene.grasps[g];
      bool a = gr.classes.empty();
      for (const std::string& c : gr.classes) {
        if (c == o.name || std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) a = true;
      }
      applies_[static_cast<std::size_t>(i) * g_ + g] = a ? 1 : 0;
    }
  }
  // Atoms of the DFA, matched by text against the scene's propositions.
  for (const std::string& atom : dfa.atoms) {
    AtomDef def;
    bool found = false;
    const std::string key = strip_spaces(atom);
    for (const Proposition& p : scene.propositions) {
      if (strip_spaces(p.atom) != key) continue;
      found = true;
      def.holding = p.kind == Proposition::Kind::Holding;
      def.location = p.location;
      for (int o : p.objects) {
        if (o >= 0 && o < n_) def.objects |= std::uint64_t{1} << o;
      }
      break;
    }
    if (!found) {
      unmatched_.push_back(atom);
      def.location = -2;  // never true
      diags.warning(scene.task.formula_loc, "task atom `" + atom + "` is not a proposition of the scene; it is always false");
    }
    atoms_.push_back(def);
  }
  for (std::size_t r = 0; r < costmap.roadmaps.size() && !has_robot_blocks_; ++r)
    for (std::uint32_t e = 0; e < costmap.endpoints() && !has_robot_blocks_; ++e)
      for (int l = 0; l < m_ && !has_robot_blocks_; ++l)
        has_robot_blocks_ = costmap.end_hit(r, e, static_cast<std::uint32_t>(l)) != 0;
  compute_orbits();
  ok_ = true;
}

namespace {
// Mask m with bits i and j exchanged.
std::uint64_t swap_bits(std::uint64_t m, int i, int j) {
  const std::uint64_t bi = (m >> i) & 1u;
  const std::uint64_t bj = (m >> j) & 1u;
  return bi == bj ? m : m ^ ((std::uint64_t{1} << i) | (std::uint64_t{1} << j));
}
bool same_bits(std::uint64_t m, int i, int j) { return ((m >> i) & 1u) == ((m >> j) & 1u); }
}  // namespace

// The transposition (i j) is an automorphism of the abstraction iff everything that reads an
// object index treats i and j alike (docs/semantics.md "Symmetry"): the shape and its pose in
// the object frame (the holding roadmap, the runtime's grasp frames), the applicable grasps,
// the GRASP/PLACE feasibility and sweeps (Costmap::grasp_ok, place_ok, primitive_hits, with
// i and j exchanged in the masks), the end overlaps (Costmap::end_hits) and every task atom.
bool Abstraction::interchangeable(int i, int j) const {
  const Costmap& cm = *costmap_;
  const Object& oi = scene_->objects[static_cast<std::size_t>(i)];
  const Object& oj = scene_->objects[static_cast<std::size_t>(j)];
  if (cm.object_shape[static_cast<std::size_t>(i)] != cm.object_shape[static_cast<std::size_t>(j)]) return false;
  if (oi.shape_pose.xyz != oj.shape_pose.xyz || oi.shape_pose.quat != oj.shape_pose.quat) return false;
  for (int g = 0; g < g_; ++g)
    if (grasp_applies(i, g) != grasp_applies(j, g)) return false;
  const std::size_t slice = static_cast<std::size_t>(p_) * static_cast<std::size_t>(g_);
  for (std::size_t k = 0; k < slice; ++k) {
    if (cm.grasp_ok[static_cast<std::size_t>(i) * slice + k] != cm.grasp_ok[static_cast<std::size_t>(j) * slice + k]) return false;
    if (cm.place_ok[static_cast<std::size_t>(i) * slice + k] != cm.place_ok[static_cast<std::size_t>(j) * slice + k]) return false;
  }
  for (const AtomDef& a : atoms_)
    if (!same_bits(a.objects, i, j)) return false;
  for (std::uint64_t m : cm.end_hits)
    if (!same_bits(m, i, j)) return false;
  if (!cm.primitive_hits.empty()) {
    const std::size_t per_object = slice * static_cast<std::size_t>(p_);
    if (cm.primitive_hits.size() < per_object * static_cast<std::size_t>(n_)) return false;  // not the scene's table
    for (int k = 0; k < n_; ++k) {
      const std::uint64_t* hk = cm.primitive_hits.data() + static_cast<std::size_t>(k) * per_object;
      if (k == i) {
        const std::uint64_t* hj = cm.primitive_hits.data() + static_cast<std::size_t>(j) * per_object;
        for (std::size_t x = 0; x < per_object; ++x)
          if (swap_bits(hk[x], i, j) != hj[x]) return false;
      } else if (k != j) {
        for (std::size_t x = 0; x < per_object; ++x)
          if (!same_bits(hk[x], i, j)) return false;
      }
    }
  }
  return true;
}

// Transpositions that are automorphisms compose ((i k) = (i j)(j k)(i j)), so "interchangeable"
// is an equivalence: each object joins the first orbit whose smallest member it swaps with.
void Abstraction::compute_orbits() {
  orbit_of_.assign(static_cast<std::size_t>(n_), 0);
  std::vector<int> reps;
  for (int i = 0; i < n_; ++i) {
    orbit_of_[static_cast<std::size_t>(i)] = i;
    for (int r : reps) {
      if (interchangeable(r, i)) {
        orbit_of_[static_cast<std::size_t>(i)] = r;
        break;
      }
    }
    if (orbit_of_[static_cast<std::size_t>(i)] == i) reps.push_back(i);
  }
  orbit_members_.clear();
  orbit_begin_.assign(1, 0);
  for (int r : reps) {
    const std::size_t before = orbit_members_.size();
    for (int i = r; i < n_; ++i)
      if (orbit_of_[static_cast<std::size_t>(i)] == r) orbit_members_.push_back(i);
    if (orbit_members_.size() - before < 2) {
      orbit_members_.resize(before);
    } else {
      orbit_begin_.push_back(static_cast<int>(orbit_members_.size()));
    }
  }
  has_orbit_ = orbit_begin_.size() > 1;
}

std::vector<std::vector<int>> Abstraction::orbits() const {
  std::vector<std::vector<int>> out;
  for (std::size_t o = 0; o + 1 < orbit_begin_.size(); ++o)
    out.emplace_back(orbit_members_.begin() + orbit_begin_[o], orbit_members_.begin() + orbit_begin_[o + 1]);
  return out;
}

std::vector<int> scene_orbit_of(const Scene& scene) {
  const int n = static_cast<int>(scene.objects.size());
  auto applies = [&](int i, const Grasp& g) {
    const Object& o = scene.objects[static_cast<std::size_t>(i)];
    if (g.classes.empty()) return true;
    for (const std::string& c : g.classes)
      if (c == o.name || std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) return true;
    return false;
  };
  auto covers = [](const Proposition& p, int i) { return std::find(p.objects.begin(), p.objects.end(), i) != p.objects.end(); };
  auto alike = [&](int i, int j) {
    const Object& a = scene.objects[static_cast<std::size_t>(i)];
    const Object& b = scene.objects[static_cast<std::size_t>(j)];
    if (!(a.shape == b.shape) || a.shape_pose.xyz != b.shape_pose.xyz || a.shape_pose.quat != b.shape_pose.quat) return false;
    for (const Grasp& g : scene.grasps)
      if (applies(i, g) != applies(j, g)) return false;
    for (const Proposition& p : scene.propositions)
      if (covers(p, i) != covers(p, j)) return false;
    return true;
  };
  std::vector<int> orbit(static_cast<std::size_t>(n));
  std::vector<int> reps;
  for (int i = 0; i < n; ++i) {
    orbit[static_cast<std::size_t>(i)] = i;
    for (int r : reps)
      if (alike(r, i)) {
        orbit[static_cast<std::size_t>(i)] = r;
        break;
      }
    if (orbit[static_cast<std::size_t>(i)] == i) reps.push_back(i);
  }
  return orbit;
}

std::string describe_orbits(const Scene& scene, const std::vector<int>& orbit_of) {
  std::string out;
  const int n = static_cast<int>(std::min(orbit_of.size(), scene.objects.size()));
  for (int r = 0; r < n; ++r) {
    if (orbit_of[static_cast<std::size_t>(r)] != r) continue;
    std::vector<int> members;
    for (int i = r; i < n; ++i)
      if (orbit_of[static_cast<std::size_t>(i)] == r) members.push_back(i);
    if (members.size() < 2) continue;
    std::vector<std::string> common = scene.objects[static_cast<std::size_t>(r)].classes;
    out += "interchangeable:";
    for (int i : members) {
      const Object& o = scene.objects[static_cast<std::size_t>(i)];
      out += " " + o.name;
      std::vector<std::string> keep;
      for (const std::string& c : common)
        if (std::find(o.classes.begin(), o.classes.end(), c) != o.classes.end()) keep.push_back(c);
      common = std::move(keep);
    }
    if (!common.empty()) {
      out += common.size() == 1 ? " (class" : " (classes";
      for (const std::string& c : common) out += " " + c;
      out += ")";
    }
    out += "\n";
  }
  return out;
}

StateId Abstraction::canonical(StateId s) const { return symmetric() ? canonical_impl(s, nullptr) : s; }

StateId Abstraction::canonical(StateId s, std::vector<int>& perm) const {
  perm.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) perm[static_cast<std::size_t>(i)] = i;
  return symmetric() ? canonical_impl(s, perm.data()) : s;
}

// docs/semantics.md "Symmetry", "Canonical form". Per orbit, the members' keys
// 2*loc + (aligned ? 0 : 1) sorted ascending (ties: the lower real index first) go to the
// members in ascending index order; only objects in ELSE can share a loc value.
StateId Abstraction::canonical_impl(StateId s, int* perm) const {
  // One division per digit to read the state, multiplications to write it back.
  std::array<int, kMaxObjects> loc;  // filled before read: no zeroing on the hot path
  const int ee = static_cast<int>(s % ee_radix_);
  StateId rest = s / ee_radix_;
  for (int i = 0; i < n_; ++i) {
    const StateId q = rest / loc_radix_;
    loc[static_cast<std::size_t>(i)] = static_cast<int>(rest - q * loc_radix_);
    rest = q;
  }
  const int at = ee - 2 - m_;
  const int aligned = (at >= 0 && ee < hover_base_) ? at / g_ : -1;
  int new_aligned = aligned;
  std::array<int, kMaxObjects> key;
  std::array<int, kMaxObjects> who;
  for (std::size_t o = 0; o + 1 < orbit_begin_.size(); ++o) {
    const int* mem = orbit_members_.data() + orbit_begin_[o];
    const int k = orbit_begin_[o + 1] - orbit_begin_[o];
    for (int t = 0; t < k; ++t) {
      const int i = mem[t];
      // Insertion by (key, index): members come in ascending index, so equal keys stay in order.
      const int kv = 2 * loc[static_cast<std::size_t>(i)] + (i == aligned ? 0 : 1);
      int u = t;
      while (u > 0 && key[static_cast<std::size_t>(u - 1)] > kv) {
        key[static_cast<std::size_t>(u)] = key[static_cast<std::size_t>(u - 1)];
        who[static_cast<std::size_t>(u)] = who[static_cast<std::size_t>(u - 1)];
        --u;
      }
      key[static_cast<std::size_t>(u)] = kv;
      who[static_cast<std::size_t>(u)] = i;
    }
    for (int t = 0; t < k; ++t) {
      const int dst = mem[t];
      const int src = who[static_cast<std::size_t>(t)];
      loc[static_cast<std::size_t>(dst)] = key[static_cast<std::size_t>(t)] >> 1;
      if (src == aligned) new_aligned = dst;
      if (perm != nullptr) perm[src] = dst;
    }
  }
  StateId out = 0;
  for (int i = n_ - 1; i >= 0; --i) out = out * loc_radix_ + static_cast<StateId>(loc[static_cast<std::size_t>(i)]);
  const int new_ee = new_aligned != aligned ? 2 + m_ + new_aligned * g_ + at % g_ : ee;
  return out * ee_radix_ + static_cast<StateId>(new_ee);
}

bool Abstraction::grasp_applies(int object, int grasp) const {
  return applies_[static_cast<std::size_t>(object) * g_ + grasp] != 0;
}

void Abstraction::decode_raw(StateId s, Raw& r) const {
  r.ee = static_cast<int>(s % ee_radix_);
  s /= ee_radix_;
  r.held = -1;
  r.held_grasp = -1;
  r.else_count = 0;
  std::fill(r.occ.begin(), r.occ.begin() + m_, -1);
  for (int i = 0; i < n_; ++i) {
    const int v = static_cast<int>(s % loc_radix_);
    s /= loc_radix_;
    r.loc[i] = v;
    if (v < m_) {
      r.occ[v] = i;
    } else if (v == m_) {
      ++r.else_count;
    } else {
      r.held = i;
      r.held_grasp = v - m_ - 1;
    }
  }
}

StateId Abstraction::encode_raw(const Raw& r) const {
  StateId s = 0;
  for (int i = n_ - 1; i >= 0; --i) s = s * loc_radix_ + static_cast<StateId>(r.loc[i]);
  return s * ee_radix_ + static_cast<StateId>(r.ee);
}

AbsState Abstraction::decode(StateId s) const {
  Raw r;
  decode_raw(s, r);
  AbsState out;
  out.loc.assign(r.loc.begin(), r.loc.begin() + n_);
  if (r.ee == 0) {
    out.ee.kind = EndEffector::Kind::Home;
  } else if (r.ee == 1) {
    out.ee.kind = EndEffector::Kind::Else;
  } else if (r.ee < 2 + m_) {
    out.ee.kind = EndEffector::Kind::Location;
    out.ee.location = r.ee - 2;
  } else if (r.ee < hover_base_) {
    out.ee.kind = EndEffector::Kind::At;
    out.ee.object = (r.ee - 2 - m_) / g_;
    out.ee.grasp = (r.ee - 2 - m_) % g_;
  } else {
    out.ee.kind = EndEffector::Kind::Hover;
    out.ee.location = (r.ee - hover_base_) / g_;
    out.ee.grasp = (r.ee - hover_base_) % g_;
  }
  return out;
}

StateId Abstraction::encode(const AbsState& s) const {
  Raw r;
  for (int i = 0; i < n_; ++i) r.loc[i] = s.loc[i];
  switch (s.ee.kind) {
    case EndEffector::Kind::Home: r.ee = 0; break;
    case EndEffector::Kind::Else: r.ee = 1; break;
    case EndEffector::Kind::Location: r.ee = 2 + s.ee.location; break;
    case EndEffector::Kind::At: r.ee = 2 + m_ + s.ee.object * g_ + s.ee.grasp; break;
    case EndEffector::Kind::Hover: r.ee = hover_base_ + s.ee.location * g_ + s.ee.grasp; break;
  }
  return encode_raw(r);
}

bool Abstraction::valid(const AbsState& s) const {
  if (static_cast<int>(s.loc.size()) != n_) return false;
  std::vector<int> seen(m_, 0);
  int held = 0;
  for (int v : s.loc) {
    if (v < 0 || v > m_ + g_) return false;
    if (v < m_ && seen[v]++ > 0) return false;
    if (v > m_) ++held;
  }
  if (held > 1) return false;
  for (int l = 0; l < m_; ++l) {
    if (!seen[static_cast<std::size_t>(l)]) continue;
    for (int sup : scene_->locations[static_cast<std::size_t>(l)].supported_by)
      if (!seen[static_cast<std::size_t>(sup)]) return false;  // rests on an empty location
  }
  switch (s.ee.kind) {
    case EndEffector::Kind::Home: return held == 0;
    case EndEffector::Kind::Else: return held == 1;
    case EndEffector::Kind::Location: return held == 1 && s.ee.location >= 0 && s.ee.location < m_;
    case EndEffector::Kind::At:
      return held == 0 && s.ee.object >= 0 && s.ee.object < n_ && s.ee.grasp >= 0 && s.ee.grasp < g_;
    case EndEffector::Kind::Hover:
      return held == 0 && s.ee.location >= 0 && s.ee.location <= m_ && s.ee.grasp >= 0 && s.ee.grasp < g_;
  }
  return false;
}

std::uint64_t Abstraction::count_valid_states() const {
  // placements(k): ways to put k objects on distinct locations or in ELSE.
  auto placements = [&](int k) {
    std::uint64_t total = 0;
    std::uint64_t binom = 1;  // C(k, j)
    for (int j = 0; j <= k; ++j) {
      const int at = k - j;  // objects on locations
      if (at <= m_) {
        std::uint64_t perm = 1;
        for (int t = 0; t < at; ++t) perm = sat_mul(perm, static_cast<std::uint64_t>(m_ - t));
        total = sat_add(total, sat_mul(binom, perm));
      }
      binom = binom * static_cast<std::uint64_t>(k - j) / static_cast<std::uint64_t>(j + 1);
    }
    return total;
  };
  // Hand empty: HOME, AT(i, g) or HOVER(p, g); holding: a location's pre-place or ELSE.
  const std::uint64_t empty = sat_mul(placements(n_), static_cast<std::uint64_t>(1 + n_ * g_ + (m_ + 1) * g_));
  const std::uint64_t holding = n_ > 0 ? sat_mul(sat_mul(static_cast<std::uint64_t>(n_ * g_), placements(n_ - 1)),
                                                 static_cast<std::uint64_t>(m_ + 1))
                                       : 0;
  return sat_add(empty, holding);
}

StateId Abstraction::initial() const {
  Raw r;
  for (int i = 0; i < n_; ++i) {
    const int init = scene_->objects[i].initial;
    r.loc[i] = (init >= 0 && init < m_) ? init : m_;
  }
  r.ee = 0;
  return encode_raw(r);
}

Abstraction Abstraction::relaxed() const {
  Abstraction a = *this;
  a.relaxed_ = true;
  a.has_robot_blocks_ = false;
  return a;
}

bool Abstraction::rule_satisfied(const CostRule& rule, int object, const Raw& raw) const {
  if (relaxed_) return true;
  const int others_else = raw.else_count - ((object >= 0 && raw.loc[object] == m_) ? 1 : 0);
  for (std::uint32_t c : rule.cond) {
    if (static_cast<int>(c) < m_) {
      const int o = raw.occ[c];
      if (o != -1 && o != object) return false;
    } else if (others_else > 0) {
      return false;
    }
  }
  return true;
}

bool Abstraction::end_clear(int roadmap, std::uint32_t e, int aligned, const Raw& raw) const {
  if (relaxed_ || e == Costmap::home_endpoint()) return true;
  const Costmap& cm = *costmap_;
  const std::uint32_t p = (e - 1) / cm.num_grasps;
  const int o = static_cast<int>(p) < m_ ? raw.occ[p] : aligned;
  return o < 0 || ((cm.end_hit(static_cast<std::size_t>(roadmap), e, p) >> o) & 1u) == 0;
}

bool Abstraction::primitive_clear(int object, std::uint32_t p, int g, const Raw& raw) const {
  const Costmap& cm = *costmap_;
  if (relaxed_ || cm.primitive_hits.empty()) return true;
  std::uint64_t in_else = 0;
  for (int j = 0; j < n_; ++j)
    if (j != object && raw.loc[j] == m_) in_else |= std::uint64_t{1} << j;
  for (int q = 0; q < p_; ++q) {
    if (q == static_cast<int>(p)) continue;
    const std::uint64_t hit = cm.primitive_hit(static_cast<std::uint32_t>(object), p, static_cast<std::uint32_t>(g),
                                               static_cast<std::uint32_t>(q));
    if (hit == 0) continue;
    if (q < m_) {
      const int o = raw.occ[q];
      if (o >= 0 && o != object && ((hit >> o) & 1u) != 0) return false;
    } else if ((hit & in_else) != 0) {
      return false;  // an object in Else may stand at that sample
    }
  }
  return true;
}

double Abstraction::get_cost(int roadmap, const std::vector<std::uint32_t>& starts,
                             const std::vector<std::uint32_t>& goals, int object, const Raw& raw,
                             RobotEdge* edge, int start_aligned, int goal_aligned) const {
  if (starts.empty() || goals.empty()) return kInf;
  double worst = 0;
  for (std::uint32_t s : starts) {
    if (!end_clear(roadmap, s, start_aligned, raw)) return kInf;
    for (std::uint32_t g : goals) {
      if (!end_clear(roadmap, g, goal_aligned, raw)) return kInf;
      WitnessPair w{s, g, 0, WitnessPair::kNoPath};
      if (s != g) {
        double best = kInf;
        for (const CostRule& rule : costmap_->at(static_cast<std::size_t>(roadmap), s, g)) {
          if (rule.cost < best && rule_satisfied(rule, object, raw)) {
            best = rule.cost;
            w.path = rule.path;
          }
        }
        if (best == kInf && relaxed_) best = kRelaxedPenalty;  // no rule at all
        if (best == kInf) return kInf;
        w.cost = best;
      }
      if (edge != nullptr) {
        edge->witnesses.push_back(w);
        if (edge->argmax < 0 || w.cost > worst) edge->argmax = static_cast<int>(edge->witnesses.size()) - 1;
      }
      worst = std::max(worst, w.cost);
    }
  }
  return worst;
}

void Abstraction::robot_actions(StateId s, std::vector<RobotEdge>& out, bool witnesses) const {
  out.clear();
  Raw r;
  decode_raw(s, r);
  const Costmap& cm = *costmap_;
  const auto G = static_cast<std::uint32_t>(g_);
  // Endpoints of pre-grasp g at an object's loc value (every Else sample for ELSE).
  auto endpoints_at = [&](int loc, int g, std::vector<std::uint32_t>& eps) {
    eps.clear();
    if (loc < m_) {
      eps.push_back(cm.endpoint(static_cast<std::uint32_t>(loc), static_cast<std::uint32_t>(g)));
    } else if (loc == m_) {
      for (int p = m_; p < p_; ++p) eps.push_back(cm.endpoint(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(g)));
    }
  };
  std::vector<std::uint32_t> starts;
  std::vector<std::uint32_t> goals;
  int start_aligned = -1;  // the object standing at the start's position when it is an Else sample
  RobotEdge e;
  const std::uint64_t here = label_raw(r, -1, 0);
  if (r.held < 0) {
    // transit(i, g): free-hand roadmap 0.
    if (r.ee == 0) {
      starts.assign(1, Costmap::home_endpoint());
    } else if (r.ee >= hover_base_) {
      // Hovering where a human took the object away: that pre-grasp (every Else sample's for
      // HOVER(ELSE, g)); an object now standing at that location is checked by end_clear.
      endpoints_at((r.ee - hover_base_) / g_, (r.ee - hover_base_) % g_, starts);
    } else {
      start_aligned = (r.ee - 2 - m_) / g_;
      const int gj = (r.ee - 2 - m_) % g_;
      endpoints_at(r.loc[start_aligned], gj, starts);
    }
    for (int i = 0; i < n_; ++i) {
      for (int g = 0; g < g_; ++g) {
        if (!grasp_applies(i, g)) continue;
        const int target_ee = 2 + m_ + i * g_ + g;
        if (r.ee == target_ee) continue;
        endpoints_at(r.loc[i], g, goals);
        e = RobotEdge{};
        e.action = {RobotAction::Kind::Transit, i, g, -1};
        e.roadmap = 0;
        const double c = get_cost(0, starts, goals, i, r, witnesses ? &e : nullptr, start_aligned, i);
        if (c == kInf) continue;
        e.cost = c;
        e.to = successor(s, r, -1, 0, target_ee);
        e.label = here;
        out.push_back(std::move(e));
      }
    }
    // grab: ee = AT(i, g), GRASP feasible at loc_i (every Else sample for ELSE).
    if (r.ee >= 2 + m_ && r.ee < hover_base_) {
      const int i = (r.ee - 2 - m_) / g_;
      const int g = (r.ee - 2 - m_) % g_;
      const int li = r.loc[i];
      bool feasible = false;
      if (li < m_) {
        feasible = cm.grasp_feasible(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(li), static_cast<std::uint32_t>(g)) &&
                   primitive_clear(i, static_cast<std::uint32_t>(li), g, r);
      } else if (li == m_ && p_ > m_) {
        feasible = true;
        for (int p = m_; p < p_; ++p) {
          feasible = feasible && cm.grasp_feasible(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(g)) &&
                     primitive_clear(i, static_cast<std::uint32_t>(p), g, r);
        }
      }
      const bool penalised = !feasible && relaxed_ && (li < m_ || p_ > m_);
      if ((feasible || penalised) && scene_->costs.grasp < kInf && supports_hold(r, i, m_ + 1 + g)) {
        e = RobotEdge{};
        e.action = {RobotAction::Kind::Grab, i, g, -1};
        e.cost = scene_->costs.grasp + (penalised ? kRelaxedPenalty : 0.0);
        e.to = successor(s, r, i, m_ + 1 + g, li < m_ ? 2 + li : 1);
        e.label = label_raw(r, i, m_ + 1 + g);
        out.push_back(std::move(e));
      }
    }
  } else {
    const int i = r.held;
    const int g = r.held_grasp;
    const std::size_t hr_idx = static_cast<std::size_t>(cm.object_shape[i]) * G + static_cast<std::uint32_t>(g);
    const int roadmap = hr_idx < cm.holding_roadmap.size() ? cm.holding_roadmap[hr_idx] : -1;
    // transfer(l): holding roadmap of (shape of i, g).
    if (roadmap >= 0) {
      if (r.ee == 1) {
        endpoints_at(m_, g, starts);
      } else {
        endpoints_at(r.ee - 2, g, starts);
      }
      for (int l = 0; l < m_; ++l) {
        if (r.ee == 2 + l) continue;
        goals.assign(1, cm.endpoint(static_cast<std::uint32_t>(l), static_cast<std::uint32_t>(g)));
        e = RobotEdge{};
        e.action = {RobotAction::Kind::Transfer, i, g, l};
        e.roadmap = roadmap;
        const double c = get_cost(roadmap, starts, goals, i, r, witnesses ? &e : nullptr);
        if (c == kInf) continue;
        e.cost = c;
        e.to = successor(s, r, -1, 0, 2 + l);
        e.label = here;
        out.push_back(std::move(e));
      }
    }
    // drop: ee = l, l unoccupied, PLACE feasible.
    if (r.ee >= 2 && r.ee < 2 + m_) {
      const int l = r.ee - 2;
      const bool place = cm.place_feasible(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(l), static_cast<std::uint32_t>(g)) &&
                         primitive_clear(i, static_cast<std::uint32_t>(l), g, r);
      if (r.occ[l] == -1 && (place || relaxed_) && scene_->costs.place < kInf && supports_hold(r, i, l)) {
        e = RobotEdge{};
        e.action = {RobotAction::Kind::Drop, i, g, l};
        e.cost = scene_->costs.place + (place ? 0.0 : kRelaxedPenalty);
        e.to = successor(s, r, i, l, 2 + m_ + i * g_ + g);
        e.label = label_raw(r, i, l);
        out.push_back(std::move(e));
      }
    }
  }
}

Abstraction::RobotPlace Abstraction::robot_place(StateId s) const {
  RobotPlace out;
  if (!has_robot_blocks_) return out;
  const Costmap& cm = *costmap_;
  const int ee = static_cast<int>(s % ee_radix_);
  if (ee == 0) {
    out.roadmap = 0;
    out.endpoint = Costmap::home_endpoint();
  } else if (ee >= hover_base_) {
    const int p = (ee - hover_base_) / g_;
    if (p < m_) {
      out.roadmap = 0;
      out.endpoint = cm.endpoint(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>((ee - hover_base_) % g_));
    }
  } else if (ee >= 2 + m_) {
    const int j = (ee - 2 - m_) / g_;
    const int lj = static_cast<int>((s / loc_pow_[j]) % loc_radix_);
    if (lj < m_) {
      out.roadmap = 0;
      out.endpoint = cm.endpoint(static_cast<std::uint32_t>(lj), static_cast<std::uint32_t>((ee - 2 - m_) % g_));
    }
  } else if (ee >= 2) {
    for (int i = 0; i < n_; ++i) {
      const int li = static_cast<int>((s / loc_pow_[i]) % loc_radix_);
      if (li <= m_) continue;
      const int g = li - m_ - 1;
      const std::size_t hr = static_cast<std::size_t>(cm.object_shape[i]) * g_ + g;
      out.roadmap = hr < cm.holding_roadmap.size() ? cm.holding_roadmap[hr] : -1;
      out.endpoint = cm.endpoint(static_cast<std::uint32_t>(ee - 2), static_cast<std::uint32_t>(g));
      break;
    }
  }
  return out;
}

bool Abstraction::in_the_way(const RobotPlace& place, int object, int location) const {
  if (place.roadmap < 0 || location < 0) return false;
  return ((costmap_->end_hit(static_cast<std::size_t>(place.roadmap), place.endpoint, static_cast<std::uint32_t>(location)) >>
           object) & 1u) != 0;
}

void Abstraction::human_actions(StateId s, std::vector<HumanEdge>& out, bool robot_in_the_way) const {
  out.clear();
  Raw r;
  decode_raw(s, r);
  // Where the robot is, when the state says so: a human cannot set an object down where it
  // would overlap the robot (or the object it holds) there (Costmap::end_hits).
  const RobotPlace here = robot_in_the_way ? robot_place(s) : RobotPlace{};
  for (int i = 0; i < n_; ++i) {
    const int li = r.loc[i];
    if (li > m_) continue;  // in the hand
    const int ee_after = static_cast<int>(ee_after_move(static_cast<std::uint32_t>(r.ee), i, li));
    for (int t = -1; t < m_; ++t) {
      if (t >= 0 && r.occ[t] != -1) continue;  // occupied (also excludes t == loc_i)
      if (t >= 0 && in_the_way(here, i, t)) continue;  // the robot is in the way
      const int nl = t < 0 ? m_ : t;
      if (!supports_hold(r, i, nl)) continue;  // would leave something resting on nothing
      out.push_back({i, t, successor(s, r, i, nl, ee_after), label_raw(r, i, nl)});
    }
  }
}

std::uint64_t Abstraction::label(StateId s) const {
  Raw r;
  decode_raw(s, r);
  return label_raw(r, -1, 0);
}

std::uint64_t Abstraction::label_raw(const Raw& r, int changed, int new_loc) const {
  std::uint64_t letter = 0;
  int held = r.held;
  if (changed >= 0) {
    if (new_loc > m_) {
      held = changed;
    } else if (held == changed) {
      held = -1;
    }
  }
  for (std::size_t b = 0; b < atoms_.size(); ++b) {
    const AtomDef& a = atoms_[b];
    bool v = false;
    if (a.holding) {
      v = held >= 0 && ((a.objects >> held) & 1u) != 0;
    } else if (a.location >= 0 && a.location < m_) {
      int o = r.occ[a.location];
      if (changed >= 0) {
        if (new_loc == a.location) {
          o = changed;
        } else if (o == changed) {
          o = -1;
        }
      }
      v = o >= 0 && ((a.objects >> o) & 1u) != 0;
    }
    if (v) letter |= std::uint64_t{1} << b;
  }
  return letter;
}

StateId Abstraction::successor(StateId s, const Raw& r, int obj, int new_loc, int new_ee) const {
  StateId t = s - static_cast<StateId>(r.ee) + static_cast<StateId>(new_ee);
  if (obj >= 0) {
    t = t - loc_pow_[obj] * static_cast<StateId>(r.loc[obj]) + loc_pow_[obj] * static_cast<StateId>(new_loc);
  }
  return t;
}

std::vector<std::string> Abstraction::label_atoms(StateId s) const {
  const std::uint64_t letter = label(s);
  std::vector<std::string> out;
  for (std::size_t b = 0; b < dfa_->atoms.size(); ++b) {
    if (((letter >> b) & 1u) != 0) out.push_back(dfa_->atoms[b]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string Abstraction::loc_name(int loc) const {
  if (loc >= 0 && loc < m_) return scene_->locations[loc].name;
  if (loc == m_) return "else";
  return "hand:" + scene_->grasps[loc - m_ - 1].name;
}

std::string Abstraction::ee_name(const EndEffector& ee) const {
  switch (ee.kind) {
    case EndEffector::Kind::Home: return "home";
    case EndEffector::Kind::Else: return "else";
    case EndEffector::Kind::Location: return scene_->locations[ee.location].name;
    case EndEffector::Kind::At: return "at:" + scene_->objects[ee.object].name + ":" + scene_->grasps[ee.grasp].name;
    case EndEffector::Kind::Hover: return "hover:" + loc_name(ee.location) + ":" + scene_->grasps[ee.grasp].name;
  }
  return "?";
}

std::string Abstraction::state_name(StateId s) const {
  const AbsState a = decode(s);
  std::string out;
  for (int i = 0; i < n_; ++i) {
    if (i > 0) out += ' ';
    out += scene_->objects[i].name;
    out += ':';
    const int v = a.loc[i];
    if (v > m_) {
      out += "hand(" + scene_->grasps[v - m_ - 1].name + ")";
    } else {
      out += loc_name(v);
    }
  }
  out += " | ee=";
  if (a.ee.kind == EndEffector::Kind::At) {
    out += "at(" + scene_->objects[a.ee.object].name + "," + scene_->grasps[a.ee.grasp].name + ")";
  } else if (a.ee.kind == EndEffector::Kind::Hover) {
    out += "hover(" + loc_name(a.ee.location) + "," + scene_->grasps[a.ee.grasp].name + ")";
  } else {
    out += ee_name(a.ee);
  }
  return out;
}

std::string Abstraction::action_name(const RobotAction& a) const {
  switch (a.kind) {
    case RobotAction::Kind::Transit:
      return "transit(" + scene_->objects[a.object].name + "," + scene_->grasps[a.grasp].name + ")";
    case RobotAction::Kind::Grab: return "grab";
    case RobotAction::Kind::Transfer: return "transfer(" + scene_->locations[a.location].name + ")";
    case RobotAction::Kind::Drop: return "drop";
  }
  return "?";
}

std::string Abstraction::action_name(const HumanEdge& e) const {
  return "move(" + scene_->objects[e.object].name + "," + (e.target < 0 ? std::string("else") : scene_->locations[e.target].name) + ")";
}

std::string Abstraction::action_text(const RobotAction& a) const {
  const std::string obj = a.object >= 0 ? scene_->objects[a.object].name : "?";
  const std::string gr = a.grasp >= 0 ? scene_->grasps[a.grasp].name : "?";
  switch (a.kind) {
    case RobotAction::Kind::Transit: return "move the empty hand to grasp " + obj + " with " + gr;
    case RobotAction::Kind::Grab: return "grab " + obj + " with " + gr;
    case RobotAction::Kind::Transfer: return "carry " + obj + " to " + scene_->locations[a.location].name;
    case RobotAction::Kind::Drop: return "place " + obj + " at " + scene_->locations[a.location].name;
  }
  return "?";
}

std::string Abstraction::action_text(const HumanEdge& e) const {
  return scene_->objects[e.object].name + " to " + (e.target < 0 ? std::string("else") : scene_->locations[e.target].name);
}

}  // namespace rsc
