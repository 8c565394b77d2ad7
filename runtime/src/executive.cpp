// The executive (docs/runtime.md): γ, DFA tracking, human-move counting, row lookup.
// Semantics: docs/semantics.md "Abstract states", "Robot actions", "Human actions", "The game".
#include "rsc/executive.hpp"

#include "rsc/rules.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace rsc::rt {

// Defined in table_io.cpp: whether `a` is enabled in `v` with canonical fields.
bool detail_action_enabled(const StrategyTable& t, const AbstractState& v, const Action& a);
bool detail_state_valid(const StrategyTable& t, const AbstractState& v, std::string* why);

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();


double dist3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  return std::sqrt(x * x + y * y + z * z);
}

// Rotation of b relative to a about a's z axis (the twist of conj(a) * b), in [0, pi].
double twist_angle(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double px = -a[0], py = -a[1], pz = -a[2], pw = a[3];
  const double qx = b[0], qy = b[1], qz = b[2], qw = b[3];
  const double w = pw * qw - px * qx - py * qy - pz * qz;
  const double z = pw * qz + px * qy - py * qx + pz * qw;
  double ang = std::fabs(2.0 * std::atan2(z, w));
  if (ang > std::numbers::pi) ang = 2.0 * std::numbers::pi - ang;
  return ang;
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

}  // namespace

const char* to_string(DecisionStatus s) {
  switch (s) {
    case DecisionStatus::Ok: return "ok";
    case DecisionStatus::Done: return "done";
    case DecisionStatus::NotGuaranteed: return "not guaranteed";
    case DecisionStatus::NoAction: return "no action";
    case DecisionStatus::NeedsPlanning: return "needs planning";
    case DecisionStatus::NoProgress: return "no progress";
  }
  return "?";
}

namespace {
std::shared_ptr<const StrategyTable> checked(std::shared_ptr<const StrategyTable> t) {
  if (!t) throw std::invalid_argument("rsc::rt::Executive: the table is null");
  auto [err, msg] = validate_table(*t);
  if (err != LoadError::Ok)
    throw std::invalid_argument(std::string("rsc::rt::Executive: the table is invalid (") + to_string(err) + "): " + msg);
  return t;
}
bool options_valid(const ExecutiveOptions& o) {
  auto ok = [](double d) { return d >= 0; };  // false for NaN
  return ok(o.position_hysteresis) && ok(o.angle_hysteresis) && ok(o.joint_hysteresis) &&
         ok(o.quaternion_norm_tolerance) && ok(o.grasp_angle_tolerance) && ok(o.grasp_position_tolerance);
}
std::string fmt(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  return buf;
}
// Full rotation angle between two unit quaternions, in [0, pi].
double rotation_angle(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const double na = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
  const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3]);
  if (na == 0 || nb == 0) return std::numbers::pi;
  const double dot = std::fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) / (na * nb);
  return 2.0 * std::acos(std::min(1.0, dot));
}
}  // namespace

Executive::Executive(StrategyTable table, ExecutiveOptions options)
    : Executive(std::make_shared<const StrategyTable>(std::move(table)), options) {}

Executive::Executive(std::shared_ptr<const StrategyTable> table, ExecutiveOptions options)
    : t_(checked(std::move(table))), opt_(options) {
  if (!options_valid(opt_)) throw std::invalid_argument("rsc::rt::Executive: negative or NaN option");
  init();
}

std::optional<Executive> Executive::create(std::shared_ptr<const StrategyTable> table, std::string* error,
                                           ExecutiveOptions options) {
  try {
    return Executive(std::move(table), options);
  } catch (const std::invalid_argument& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

bool Executive::set_options(const ExecutiveOptions& options) {
  if (!options_valid(options)) return false;
  opt_ = options;
  return true;
}

// Max-norm joint distance; a continuous joint's difference is taken modulo 2π.
double Executive::jdist(const std::vector<double>& a, const std::vector<double>& b) const {
  double d = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    double x = std::fabs(a[i] - b[i]);
    if (i < wrap_.size() && wrap_[i]) {
      x = std::fmod(x, 2 * std::numbers::pi);
      x = std::min(x, 2 * std::numbers::pi - x);
    }
    d = std::max(d, x);
  }
  return d;
}

std::optional<std::vector<std::uint32_t>> Executive::joint_order(const std::vector<std::string>& names,
                                                                 std::string* error) const {
  auto fail = [&](std::string m) -> std::optional<std::vector<std::uint32_t>> {
    if (error) *error = std::move(m);
    return std::nullopt;
  };
  const StrategyTable& t = *t_;
  if (t.joints.empty()) return fail("the table carries no joint names (compiled without them)");
  if (names.size() != t.joints.size())
    return fail("expected " + std::to_string(t.joints.size()) + " joint names, got " + std::to_string(names.size()));
  std::vector<std::uint32_t> order(t.joints.size());
  for (std::size_t j = 0; j < t.joints.size(); ++j) {
    auto it = std::find(names.begin(), names.end(), t.joints[j].name);
    if (it == names.end()) return fail("joint " + t.joints[j].name + " of the table is not in the joint state");
    order[j] = static_cast<std::uint32_t>(it - names.begin());
  }
  for (std::size_t a = 0; a < names.size(); ++a)
    for (std::size_t b = a + 1; b < names.size(); ++b)
      if (names[a] == names[b]) return fail("joint " + names[a] + " appears twice in the joint state");
  return order;
}

void Executive::init() {
  wrap_.assign(t_->dof, 0);
  for (std::size_t j = 0; j < t_->joints.size() && j < wrap_.size(); ++j) wrap_[j] = t_->joints[j].continuous ? 1 : 0;
  L_ = static_cast<std::uint32_t>(t_->locations.size());
  G_ = static_cast<std::uint32_t>(t_->grasps.size());
  n_ = static_cast<std::uint32_t>(t_->objects.size());
  index_.reserve(t_->states.size());
  for (std::size_t i = 0; i < t_->states.size(); ++i) index_.emplace_back(t_->states[i], static_cast<std::uint32_t>(i));
  std::sort(index_.begin(), index_.end());
  sym_ = Symmetry(*t_);
  canon_.loc.reserve(n_);
  perm_.reserve(n_);
  inv_.assign(n_, 0);
  edge_begin_.assign(std::size_t{t_->dfa.num_states} + 1, 0);
  for (const auto& e : t_->dfa.edges)
    if (e.src < t_->dfa.num_states) ++edge_begin_[e.src + 1];
  for (std::size_t q = 0; q < t_->dfa.num_states; ++q) edge_begin_[q + 1] += edge_begin_[q];
  row_names_.reserve(t_->rows.size());
  std::size_t longest = 0;
  for (const Row& r : t_->rows) {
    row_names_.push_back(action_name(*t_, r.action));
    longest = std::max(longest, row_names_.back().size());
  }
  // Scratch space sized once: the steady state allocates nothing.
  std::size_t longest_object = 0;  // a reduced table names the real object (next())
  for (const std::string& o : t_->objects) longest_object = std::max(longest_object, o.size());
  decision_.name.reserve(longest + (t_->orbit_of.empty() ? 0 : longest_object));
  decision_.reason.reserve(256);
  obs_result_.error.reserve(128);
  scratch_.loc.reserve(n_);
  obs_result_.state.loc.reserve(n_);
  last_state_.loc.reserve(n_);
  owner_.resize(L_);
  owner_d_.resize(L_);
  joints_.reserve(t_->dof);
  poses_.reserve(n_);
  reset();
}

void Executive::reset() {
  moves_ = 0;
  lost_ = false;
  pending_.reset();
  joints_.clear();
  poses_.clear();
  last_row_ = -1;
  repeats_ = 0;
  observed_since_next_ = progress_since_next_ = false;
  if (t_->initial_state < t_->states.size()) cur_ = t_->states[t_->initial_state];
  bool matched = true;
  q_ = step(t_->dfa.initial, letter(cur_), &matched);
  if (!matched) lost_ = true;
}

std::uint64_t Executive::letter(const AbstractState& v) const {
  std::uint64_t bits = 0;
  for (std::size_t a = 0; a < t_->propositions.size() && a < 64; ++a) {
    const Proposition& p = t_->propositions[a];
    bool holds = false;
    for (std::uint32_t o : p.objects) {
      if (o >= v.loc.size()) continue;
      switch (p.kind) {
        case PropKind::At: holds = holds || v.loc[o] == p.location; break;
        case PropKind::Holding: holds = holds || v.loc[o] > L_; break;
      }
    }
    if (holds) bits |= std::uint64_t{1} << a;
  }
  return bits;
}

std::uint32_t Executive::step(std::uint32_t q, std::uint64_t letter, bool* matched) const {
  if (matched) *matched = false;
  if (q >= t_->dfa.num_states) return q;
  for (std::size_t i = edge_begin_[q]; i < edge_begin_[q + 1]; ++i)
    for (const Cube& c : t_->dfa.edges[i].cubes)
      if ((letter & c.care) == c.value) {
        if (matched) *matched = true;
        return t_->dfa.edges[i].dst;
      }
  return q;
}

std::optional<AbstractState> Executive::apply(const AbstractState& v, const Action& a) const {
  if (!detail_action_enabled(*t_, v, a)) return std::nullopt;
  AbstractState w = v;
  switch (a.kind) {
    case ActionKind::Transit: w.ee = Ee::at(a.object, a.grasp); break;
    case ActionKind::Grab: {
      const std::uint32_t from = v.loc[a.object];
      w.loc[a.object] = L_ + 1 + a.grasp;
      w.ee = from < L_ ? Ee::at_location(from) : Ee::elsewhere();
      break;
    }
    case ActionKind::Transfer: w.ee = Ee::at_location(a.location); break;
    case ActionKind::Drop:
      w.loc[a.object] = a.location;
      w.ee = Ee::at(a.object, a.grasp);
      break;
  }
  return w;
}

int Executive::state_index(const AbstractState& v) const {
  if (!sym_.symmetric()) return lookup(v);
  sym_.canonical(v, canon_, perm_);
  return lookup(canon_);
}

int Executive::lookup(const AbstractState& v) const {
  auto it = std::lower_bound(index_.begin(), index_.end(), v,
                             [](const auto& e, const AbstractState& s) { return e.first < s; });
  if (it == index_.end() || it->first != v) return -1;
  return static_cast<int>(it->second);
}

void Executive::feed(const AbstractState& v) {
  cur_ = v;
  bool matched = true;
  q_ = step(q_, letter(v), &matched);
  if (!matched) lost_ = true;
}


const ObserveResult& Executive::observe_symbolic(const std::vector<int>& object_locs, EeObs ee) {
  ObserveResult& r = obs_result_;
  r.ok = false;
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  if (object_locs.size() != n_) {
    r.error = "expected " + std::to_string(n_) + " object locations, got " + std::to_string(object_locs.size());
    return r;
  }
  scratch_.ee = ee;
  scratch_.loc.clear();
  for (int l : object_locs) {
    if (l < 0 || static_cast<std::uint64_t>(l) >= std::uint64_t{L_} + 1 + G_) {
      r.error = "object location code " + std::to_string(l) + " out of range 0.." + std::to_string(L_ + G_);
      return r;
    }
    scratch_.loc.push_back(static_cast<std::uint32_t>(l));
  }
  return observe_state(scratch_);
}

const ObserveResult& Executive::observe_state(const AbstractState& v) {
  ObserveResult& r = obs_result_;
  std::string why;
  if (!detail_state_valid(*t_, v, &why)) {
    r.ok = false;
    r.robot_action_confirmed = r.unexplained = false;
    r.human_moves = 0;
    r.error = "invalid abstract state: " + why;
    return r;
  }
  joints_.clear();
  poses_.clear();
  return observe(v);
}

const ObserveResult& Executive::observe_continuous(const ContinuousObs& obs) {
  ObserveResult& r = obs_result_;
  r.ok = false;
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  // γ gives valid states by construction (one object per location, one in the hand).
  if (!classify_into(obs, scratch_, &r.error)) return r;
  joints_ = obs.joints;
  poses_ = obs.objects;
  return observe(scratch_);
}

const ObserveResult& Executive::observe_continuous(const ContinuousObs& obs, EeObs ee) {
  ObserveResult& r = obs_result_;
  r.ok = false;
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  if (!classify_into(obs, scratch_, &r.error)) return r;
  scratch_.ee = ee;
  std::string why;
  if (!detail_state_valid(*t_, scratch_, &why)) {
    r.error = "invalid abstract state with the given end-effector: " + why;
    return r;
  }
  joints_ = obs.joints;
  poses_ = obs.objects;
  return observe(scratch_);
}

// The state after `b` by the human moves that explain the object changes towards `v`, the
// moved objects, and how many differences remain unexplained (docs/semantics.md "Human actions":
// objects move only between L and ELSE, never in or out of the hand).
namespace {
struct Explanation {
  std::vector<std::uint32_t> moved;
  int unexplained = 0;
};
Explanation explain(const AbstractState& b, const AbstractState& v, std::uint32_t L) {
  Explanation e;
  AbstractState after = b;
  for (std::uint32_t i = 0; i < b.loc.size(); ++i) {
    if (b.loc[i] == v.loc[i]) continue;
    if (b.loc[i] <= L && v.loc[i] <= L) {
      e.moved.push_back(i);
      after.loc[i] = v.loc[i];
      after.ee = ee_after_move(after.ee, i, b.loc[i]);
    } else {
      ++e.unexplained;
    }
  }
  // The hand was at the pre-grasp of an object in ELSE that is still in ELSE but the hand
  // now hovers there aligned with nothing: the human moved it within ELSE (one move).
  if (after.ee.kind == EeKind::At && v.ee == Ee::hover(L, after.ee.grasp) && after.ee.object < b.loc.size() &&
      b.loc[after.ee.object] == L && v.loc[after.ee.object] == L) {
    e.moved.push_back(after.ee.object);
    std::sort(e.moved.begin(), e.moved.end());
    after.ee = ee_after_move(after.ee, after.ee.object, L);
  }
  if (after.ee != v.ee) ++e.unexplained;
  return e;
}
}  // namespace

const ObserveResult& Executive::observe(const AbstractState& v) {
  ObserveResult& r = obs_result_;
  r.ok = true;
  r.error.clear();
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  r.state = v;
  observed_since_next_ = true;
  if (v == cur_) return r;  // nothing happened (the robot has not finished, the human passed)

  std::optional<AbstractState> expected;
  if (pending_) expected = apply(cur_, *pending_);
  Explanation e0 = explain(cur_, v, L_);
  bool robot = false;
  Explanation e = e0;
  if (expected) {
    Explanation e1 = explain(*expected, v, L_);
    // Prefer "the robot has not acted yet" on ties: a hand seen between two configurations
    // does not confirm the action.
    if (std::pair(e1.unexplained, e1.moved.size()) < std::pair(e0.unexplained, e0.moved.size())) {
      robot = true;
      e = std::move(e1);
    }
  }
  if (robot) {
    feed(*expected);
    pending_.reset();
    r.robot_action_confirmed = true;
  }
  // Human moves one at a time, in object order, deferring a move whose target is still
  // occupied (e.g. two objects swapped); each intermediate state is a letter of the trace.
  std::vector<std::uint32_t> todo = e.moved;
  while (!todo.empty()) {
    bool progress = false;
    for (std::size_t k = 0; k < todo.size(); ++k) {
      const std::uint32_t i = todo[k];
      const std::uint32_t target = v.loc[i];
      bool occupied = false;
      if (target < L_)
        for (std::uint32_t j = 0; j < n_; ++j) occupied = occupied || (j != i && cur_.loc[j] == target);
      if (occupied) continue;
      AbstractState w = cur_;
      w.loc[i] = target;
      w.ee = ee_after_move(w.ee, i, cur_.loc[i]);
      feed(w);
      ++moves_;
      ++r.human_moves;
      todo.erase(todo.begin() + static_cast<std::ptrdiff_t>(k));
      progress = true;
      break;
    }
    if (!progress) {  // a cycle of moves through occupied places: count them, one letter
      AbstractState w = cur_;
      for (std::uint32_t i : todo) {
        w.ee = ee_after_move(w.ee, i, w.loc[i]);
        w.loc[i] = v.loc[i];
        ++moves_;
        ++r.human_moves;
      }
      todo.clear();
      if (w.ee != v.ee || !detail_state_valid(*t_, w, nullptr)) w = v;
      feed(w);
    }
  }
  if (cur_ != v) {
    r.unexplained = true;
    // Only the hand's abstract value differs: no new label, no letter. Objects entering or
    // leaving the hand without grab/drop change the label: read it.
    if (letter(cur_) != letter(v)) feed(v);
    else cur_ = v;
  }
  if (pending_ && !apply(cur_, *pending_)) pending_.reset();
  if (r.robot_action_confirmed || (r.human_moves > 0 && !guarantee_lost())) progress_since_next_ = true;
  return r;
}

std::optional<AbstractState> Executive::classify(const ContinuousObs& obs, std::string* error) const {
  AbstractState v;
  if (!classify_into(obs, v, error)) return std::nullopt;
  return v;
}

bool Executive::classify_into(const ContinuousObs& obs, AbstractState& v, std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  const StrategyTable& t = *t_;
  if (obs.objects.size() != n_)
    return fail("expected " + std::to_string(n_) + " object poses, got " + std::to_string(obs.objects.size()));
  if (obs.joints.size() != t.dof)
    return fail("expected " + std::to_string(t.dof) + " joint values, got " + std::to_string(obs.joints.size()));
  if (!all_finite(obs.joints)) return fail("joint values are not finite");
  if (obs.scene_fingerprint != 0 && t.scene_fingerprint != 0 && obs.scene_fingerprint != t.scene_fingerprint)
    return fail("the observation is of another scene (fingerprint differs from the table's)");
  for (std::size_t j = 0; j < t.joints.size() && j < obs.joints.size(); ++j) {
    const JointInfo& ji = t.joints[j];
    if (ji.continuous) continue;
    const double m = t.joint_tolerance;
    if (obs.joints[j] < ji.lower - m || obs.joints[j] > ji.upper + m)
      return fail("joint " + ji.name + " = " + fmt(obs.joints[j]) + " is outside its limits [" + fmt(ji.lower) + ", " +
                  fmt(ji.upper) + "] (another robot, or joints in another order: see joint_order)");
  }
  if (obs.held_object < -1 || obs.held_object >= static_cast<int>(n_)) return fail("held object out of range");
  if (obs.held_grasp < -1 || obs.held_grasp >= static_cast<int>(G_)) return fail("held grasp out of range");
  for (std::uint32_t i = 0; i < n_; ++i) {
    if (static_cast<int>(i) == obs.held_object) continue;  // its pose is not used
    const ObjPose& p = obs.objects[i];
    for (double d : p.xyz)
      if (!std::isfinite(d)) return fail("object " + t.objects[i] + ": position not finite");
    double nq = 0;
    for (double d : p.quat) {
      if (!std::isfinite(d)) return fail("object " + t.objects[i] + ": quaternion not finite");
      nq += d * d;
    }
    nq = std::sqrt(nq);
    if (!(std::fabs(nq - 1.0) <= opt_.quaternion_norm_tolerance))
      return fail("object " + t.objects[i] + ": quaternion norm " + fmt(nq) +
                  " is not 1 (a zero quaternion is what a perception system that is not ready gives)");
  }
  const bool have_cur = cur_.loc.size() == n_;

  v.loc.assign(n_, L_);
  // Objects at locations: each location takes the nearest object within its tolerances
  // (widened by the hysteresis for the object the current state has there).
  std::fill(owner_.begin(), owner_.end(), -1);
  std::fill(owner_d_.begin(), owner_d_.end(), kInf);
  for (std::uint32_t i = 0; i < n_; ++i) {
    if (static_cast<int>(i) == obs.held_object) continue;
    int best = -1;
    double best_d = kInf;
    for (std::uint32_t l = 0; l < L_; ++l) {
      const PlaceGeom& g = t.location_geom[l];
      const bool here = have_cur && cur_.loc[i] == l;
      const double d = dist3(obs.objects[i].xyz, g.xyz);
      if (d > g.tolerance + (here ? opt_.position_hysteresis : 0.0)) continue;
      if (std::isfinite(g.angle_tolerance) &&
          twist_angle(g.quat, obs.objects[i].quat) > g.angle_tolerance + (here ? opt_.angle_hysteresis : 0.0))
        continue;
      if (d < best_d) best = static_cast<int>(l), best_d = d;
    }
    if (best >= 0 && best_d < owner_d_[best]) owner_[best] = static_cast<int>(i), owner_d_[best] = best_d;
  }
  for (std::uint32_t l = 0; l < L_; ++l)
    if (owner_[l] >= 0) v.loc[owner_[l]] = l;

  const double jt = t.joint_tolerance, jh = t.joint_tolerance + opt_.joint_hysteresis;
  if (obs.held_object >= 0) {
    const auto i = static_cast<std::uint32_t>(obs.held_object);
    std::uint32_t g = 0;
    if (obs.held_grasp >= 0) g = static_cast<std::uint32_t>(obs.held_grasp);
    else if (have_cur && cur_.loc[i] > L_) g = cur_.loc[i] - L_ - 1;
    else if (pending_ && pending_->kind == ActionKind::Grab && pending_->object == i) g = pending_->grasp;
    else return fail("the grasp of the held object is unknown: give held_grasp");
    v.loc[i] = L_ + 1 + g;
    // Holding: at the pre-place of a location (nearest within tolerance), else ELSE.
    v.ee = Ee::elsewhere();
    double best = kInf;
    for (const GraspConfig& c : t.grasp_configs) {
      if (c.position >= L_ || c.grasp != g || (c.object != kAnyObject && c.object != i)) continue;
      const double d = jdist(obs.joints, c.q);
      const bool current = cur_.ee == Ee::at_location(c.position);
      if (d <= (current ? jh : jt) && d < best) best = d, v.ee = Ee::at_location(c.position);
    }
    return true;
  }
  // Hand empty: HOME; at the nearest pre-grasp configuration (p, g), AT(i,g) when an object i
  // stands at p, else HOVER(p, g) (p = L for an Else sample); at none of them ELSE, which no
  // state of the table has (the hand is at no configuration of the game).
  v.ee = Ee::elsewhere();
  double best = kInf;
  if (const double d = jdist(obs.joints, t.home); d <= (cur_.ee.kind == EeKind::Home ? jh : jt))
    best = d, v.ee = Ee::home();
  for (const GraspConfig& c : t.grasp_configs) {
    const double d = jdist(obs.joints, c.q);
    if (d > jh || d >= best) continue;
    int obj = -1;
    if (c.position < L_) {
      obj = owner_[c.position];
    } else {  // an Else sample: the nearest object in ELSE within the sample's tolerance
      const PlaceGeom& s = t.else_samples[c.position - L_];
      double bd = kInf;
      for (std::uint32_t i = 0; i < n_; ++i) {
        if (v.loc[i] != L_) continue;
        const bool here = have_cur && cur_.loc[i] == L_ && cur_.ee.kind == EeKind::At && cur_.ee.object == i;
        const double di = dist3(obs.objects[i].xyz, s.xyz);
        if (di <= s.tolerance + (here ? opt_.position_hysteresis : 0.0) && di < bd) bd = di, obj = static_cast<int>(i);
      }
    }
    if (obj >= 0 && c.object != kAnyObject && c.object != static_cast<std::uint32_t>(obj)) continue;
    const Ee e = obj >= 0 ? Ee::at(static_cast<std::uint32_t>(obj), c.grasp) : Ee::hover(std::min(c.position, L_), c.grasp);
    if (d > (cur_.ee == e ? jh : jt)) continue;
    best = d;
    v.ee = e;
  }
  return true;
}

namespace {
const GraspConfig* find_config(const StrategyTable& t, std::uint32_t p, std::uint32_t g, std::uint32_t i) {
  const GraspConfig* any = nullptr;
  for (const GraspConfig& c : t.grasp_configs) {
    if (c.position != p || c.grasp != g) continue;
    if (c.object == i) return &c;
    if (c.object == kAnyObject) any = &c;
  }
  return any;
}
}  // namespace

// The witness of row r for this situation (docs/runtime.md "Motions"): it must end at the
// configuration the action's target asks for (transit: the pre-grasp of the object's
// observed position; transfer: the pre-place of the location) and start at the joints.
void Executive::choose_motion(const Row& r, const Action& a, Decision& d) {
  const StrategyTable& t = *t_;
  d.path = -1;
  d.motion = {};
  d.plan = PlanRequest{};
  if (joints_.empty() || t.dof == 0) {  // symbolic observations: the first witness
    if (!r.paths.empty()) {
      d.path = static_cast<int>(r.paths.front());
      d.motion = t.paths[r.paths.front()].waypoints;
    }
    return;
  }
  const GraspConfig* target = nullptr;
  PlanRequest& plan = d.plan;
  plan.object = a.object;
  plan.grasp = a.grasp;
  if (a.object < poses_.size()) plan.pose = poses_[a.object];
  auto need_target = [&](const char* why) {
    plan.kind = PlanKind::Target;
    d.reason = t.objects[a.object];
    d.reason += why;
  };
  switch (a.kind) {
    case ActionKind::Transit: {
      const std::uint32_t code = cur_.loc[a.object];
      const ObjPose& pose = poses_[a.object];
      std::uint32_t p = code;
      const PlaceGeom* place = nullptr;
      if (code < L_) {
        place = &t.location_geom[code];
      } else {  // ELSE: the Else sample it stands on
        double bd = kInf;
        for (std::uint32_t s = 0; s < t.else_samples.size(); ++s) {
          const double di = dist3(pose.xyz, t.else_samples[s].xyz);
          if (di <= t.else_samples[s].tolerance && di < bd) bd = di, p = L_ + s, place = &t.else_samples[s];
        }
        if (!place) return need_target(" is at an Else pose that is no sample: plan a transit to its pre-grasp there");
      }
      if (dist3(place->xyz, pose.xyz) > opt_.grasp_position_tolerance)
        return need_target(" is off its place's position by more than grasp_position_tolerance: plan a transit to its pre-grasp at its pose");
      if (rotation_angle(place->quat, pose.quat) > opt_.grasp_angle_tolerance)
        return need_target(" is rotated away from its place's orientation: plan a transit to its pre-grasp at its pose");
      target = find_config(t, p, a.grasp, a.object);
      if (!target) return need_target(" has no canonical pre-grasp with this grasp where it stands: plan one");
      break;
    }
    case ActionKind::Transfer: target = find_config(t, a.location, a.grasp, a.object); break;
    case ActionKind::Grab:
    case ActionKind::Drop: break;
  }
  if (r.paths.empty()) {
    if (target && jdist(joints_, target->q) > t.joint_tolerance) {
      plan.kind = PlanKind::Connect;
      plan.target = target->q;
      plan.start_gap = jdist(joints_, target->q);
      d.reason = "the row has no witness motion: plan one to the target configuration";
    }
    return;
  }
  int best = -1;
  double best_gap = kInf;
  for (std::uint32_t pi : r.paths) {
    const auto& wp = t.paths[pi].waypoints;
    if (wp.empty()) continue;
    if (target && jdist(wp.back(), target->q) > t.joint_tolerance) continue;
    const double gap = jdist(wp.front(), joints_);
    if (gap < best_gap) best_gap = gap, best = static_cast<int>(pi);
  }
  if (target) plan.target = target->q;
  if (best < 0) {
    plan.kind = PlanKind::Target;
    d.reason = "no witness motion of the row ends at the target configuration (";
    d.reason += target && target->position >= L_ ? "Else sample " + std::to_string(target->position - L_)
                                                 : "a location";
    d.reason += "): plan a motion to plan.target";
    return;
  }
  d.path = best;
  d.motion = t.paths[static_cast<std::size_t>(best)].waypoints;
  if (best_gap > t.joint_tolerance + opt_.joint_hysteresis) {
    plan.kind = PlanKind::Connect;
    plan.start_gap = best_gap;
    d.reason = "the arm is " + fmt(best_gap) + " rad (max-norm) from the start of the witness motion (joint_tolerance " +
               fmt(t.joint_tolerance) + "): plan a connecting motion to its start";
  }
}

// When the hand counts as ELSE but is near a configuration of the table, say so: it is the
// usual reason for an unexpected row (e.g. the arm started just outside joint_tolerance).
void Executive::explain_else_hand(Decision& d) const {
  const StrategyTable& t = *t_;
  if (cur_.ee.kind != EeKind::Else || joints_.empty() || t.dof == 0) return;
  double best = jdist(joints_, t.home);
  const char* what = "home";
  for (const GraspConfig& c : t.grasp_configs)
    if (const double dd = jdist(joints_, c.q); dd < best) best = dd, what = "a pre-grasp configuration";
  if (best > 10 * std::max(t.joint_tolerance, 0.01)) return;
  if (!d.reason.empty()) d.reason += "; ";
  d.reason += "the hand counts as ELSE: the joints are ";
  d.reason += fmt(best);
  d.reason += " rad (max-norm) from ";
  d.reason += what;
  d.reason += ", outside joint_tolerance ";
  d.reason += fmt(t.joint_tolerance);
}

const Decision& Executive::next() {
  const StrategyTable& t = *t_;
  Decision& d = decision_;
  d.status = DecisionStatus::NoAction;
  d.match = RowMatch::None;
  d.guaranteed = false;
  d.action = Action{};
  d.name.clear();
  d.row = d.path = -1;
  d.motion = {};
  d.plan = PlanRequest{};
  d.cost = d.value = 0;
  d.reason.clear();
  d.human_moves = moves_;
  d.q = q_;
  pending_.reset();
  if (q_ < t.dfa.num_states && t.dfa.accepting[q_]) {
    d.status = DecisionStatus::Done;
    d.guaranteed = !guarantee_lost();
    d.reason = "the task is complete (accepting DFA state)";
    last_row_ = -1;
    return d;
  }
  const long h_left = static_cast<long>(t.human_moves) - static_cast<long>(moves_);
  // A table with orbits has canonical rows (docs/semantics.md "Symmetry"): look up the
  // canonical form of the state and map the row's action back to real objects (inv_).
  const int s = state_index(cur_);
  const AbstractState& look = sym_.symmetric() ? canon_ : cur_;
  if (sym_.symmetric())
    for (std::uint32_t i = 0; i < perm_.size() && i < inv_.size(); ++i) inv_[perm_[i]] = i;
  int row = -1;
  if (s >= 0) {
    const auto [first, last] = row_range(t, static_cast<std::uint32_t>(s), q_);
    const auto lo = t.rows.begin() + static_cast<std::ptrdiff_t>(first);
    const auto hi = t.rows.begin() + static_cast<std::ptrdiff_t>(last);
    if (lo != hi) {
      if (h_left < 0) {
        row = static_cast<int>(first);  // the least h: closest to what is left
        d.match = RowMatch::LowerH;
      } else {
        for (auto it = lo; it != hi; ++it)
          if (static_cast<long>(it->h) >= h_left) {
            row = static_cast<int>(it - t.rows.begin());
            d.match = static_cast<long>(it->h) == h_left ? RowMatch::Exact : RowMatch::HigherH;
            break;
          }
        if (row < 0) {
          row = static_cast<int>(last) - 1;
          d.match = RowMatch::LowerH;
        }
      }
    }
  }
  if (row < 0) {  // not in the table: the nearest state with this q whose action is enabled here
    std::tuple<std::size_t, long, double, std::size_t> best{~std::size_t{0}, 0, 0, 0};
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      const Row& r = t.rows[i];
      if (r.q != q_ || !detail_action_enabled(t, look, r.action)) continue;
      const AbstractState& w = t.states[r.state];
      std::size_t ham = w.ee == look.ee ? 0 : 1;
      for (std::size_t j = 0; j < n_; ++j) ham += w.loc[j] != look.loc[j] ? 1 : 0;
      const std::tuple<std::size_t, long, double, std::size_t> score{ham, std::labs(static_cast<long>(r.h) - h_left),
                                                                      r.value, i};
      if (row < 0 || score < best) best = score, row = static_cast<int>(i);
    }
    if (row >= 0) d.match = RowMatch::Nearest;
  }
  if (row < 0) {
    d.status = DecisionStatus::NoAction;
    d.reason = s < 0 ? "the state is not in the table and no row with this DFA state applies"
                     : "no row for this state and DFA state (the task may no longer be completable)";
    explain_else_hand(d);
    last_row_ = -1;
    return d;
  }
  const Row& r = t.rows[static_cast<std::size_t>(row)];
  Action act = r.action;  // in real object indices
  if (sym_.symmetric() && act.object < inv_.size()) act.object = inv_[act.object];
  d.row = row;
  d.action = act;
  if (act == r.action || act.kind == ActionKind::Transfer || act.kind == ActionKind::Drop) {
    d.name = row_names_[static_cast<std::size_t>(row)];  // transfer(l) / drop(l) name no object
  } else {  // action_name of the real object, in the reserved capacity (no allocation)
    d.name = act.kind == ActionKind::Transit ? "transit(" : "grab(";
    d.name += t.objects[act.object];
    d.name += ',';
    d.name += t.grasps[act.grasp];
    d.name += ')';
  }
  d.cost = r.cost;
  d.value = r.value;
  const bool exact = d.match == RowMatch::Exact || d.match == RowMatch::HigherH;
  d.guaranteed = exact && h_left >= 0 && !lost_;

  // No progress: the same action in the same (state, q) after observations that changed
  // nothing the table explains (docs/runtime.md "No progress").
  if (observed_since_next_) {
    const bool same = last_row_ >= 0 && act == last_action_ && cur_ == last_state_ && q_ == last_q_ &&
                      !progress_since_next_;
    repeats_ = same ? repeats_ + 1 : 0;
  }
  last_row_ = row;
  last_action_ = act;
  last_state_ = cur_;
  last_q_ = q_;
  observed_since_next_ = progress_since_next_ = false;
  if (repeats_ > opt_.max_repeats) {
    d.status = DecisionStatus::NoProgress;
    d.reason = d.name + " was decided " + std::to_string(repeats_ + 1) + " times in " + state_name(t, cur_) +
               " and the observations after it showed no progress: its motion does not reach what the table "
               "expects (check the executed motion and perception)";
    return d;
  }

  choose_motion(r, act, d);  // may set plan and a reason
  if (d.plan.kind != PlanKind::None) {
    d.status = DecisionStatus::NeedsPlanning;
  } else {
    d.status = d.guaranteed ? DecisionStatus::Ok : DecisionStatus::NotGuaranteed;
  }
  if (!d.guaranteed) {
    if (!d.reason.empty()) d.reason += "; ";
    if (h_left < 0)
      d.reason += "humans moved " + std::to_string(moves_) + " times, more than k = " + std::to_string(t.human_moves);
    else if (lost_)
      d.reason += "the DFA had no edge for an observed letter";
    else if (d.match == RowMatch::LowerH)
      d.reason += "no row for this many human moves left; using the row with the nearest h";
    else
      d.reason += "the state is not in the table; using the nearest state's row";
  }
  if (d.status != DecisionStatus::Ok) explain_else_hand(d);
  pending_ = act;
  return d;
}

bool Executive::action_done() {
  if (!pending_) return false;
  std::optional<AbstractState> w = apply(cur_, *pending_);
  pending_.reset();
  if (!w) return false;
  feed(*w);
  progress_since_next_ = true;
  return true;
}

}  // namespace rsc::rt
