// The executive (docs/runtime.md): γ, DFA tracking, human-move counting, row lookup.
// Semantics: docs/semantics.md "Abstract states", "Robot actions", "Human actions", "The game".
#include "rsc/executive.hpp"

#include "rsc/rules.hpp"

#include <algorithm>
#include <cmath>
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
constexpr std::size_t kPlannedReserve = 256;  // waypoints of a reported planned motion copied without allocation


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
    case DecisionStatus::Executing: return "executing";
    case DecisionStatus::Stalled: return "stalled";
    case DecisionStatus::Diverged: return "diverged";
    case DecisionStatus::NotObserved: return "not observed";
    case DecisionStatus::ObservationRefused: return "observation refused";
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
         ok(o.quaternion_norm_tolerance) && ok(o.grasp_angle_tolerance) && ok(o.grasp_position_tolerance) &&
         ok(o.min_object_separation) && ok(o.workspace_margin) && ok(o.max_height_above_support) &&
         ok(o.tube_radius) && ok(o.stall_timeout) && ok(o.action_timeout);
}
std::string fmt(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  return buf;
}
// Appends to a string with reserved capacity without building temporaries (the hot paths
// allocate nothing while the text fits the capacity reserved in init()).
void put(std::string& s, const char* c) { s.append(c); }
void put(std::string& s, const std::string& c) { s.append(c); }
void put_num(std::string& s, double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", d);
  s.append(buf);
}
void put_uint(std::string& s, unsigned long long u) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%llu", u);
  s.append(buf);
}
void sep(std::string& s) {
  if (!s.empty()) s.append("; ");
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
double Executive::jdist(std::span<const double> a, std::span<const double> b) const {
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
double Executive::jdist(const std::vector<double>& a, const std::vector<double>& b) const {
  return jdist(std::span<const double>(a), std::span<const double>(b));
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
  rows_by_q_.assign(t_->dfa.num_states, {});
  for (std::size_t i = 0; i < t_->rows.size(); ++i)
    if (t_->rows[i].q < rows_by_q_.size()) rows_by_q_[t_->rows[i].q].push_back(static_cast<std::uint32_t>(i));
  row_names_.reserve(t_->rows.size());
  std::size_t longest = 0;
  for (const Row& r : t_->rows) {
    row_names_.push_back(action_name(*t_, r.action));
    longest = std::max(longest, row_names_.back().size());
  }
  // The box of the places an object can stand on (plausibility of observations).
  ws_lo_ = {kInf, kInf, kInf};
  ws_hi_ = {-kInf, -kInf, -kInf};
  auto grow = [&](const PlaceGeom& g) {
    for (int k = 0; k < 3; ++k) {
      ws_lo_[k] = std::min(ws_lo_[k], g.xyz[k]);
      ws_hi_[k] = std::max(ws_hi_[k], g.xyz[k]);
    }
  };
  for (const PlaceGeom& g : t_->location_geom) grow(g);
  for (const PlaceGeom& g : t_->else_samples) grow(g);
  // Scratch space sized once: the hot paths allocate nothing.
  std::size_t longest_object = 0;  // a reduced table names the real object (decide())
  for (const std::string& o : t_->objects) longest_object = std::max(longest_object, o.size());
  decision_.name.reserve(longest + (t_->orbit_of.empty() ? 0 : longest_object));
  decision_.reason.reserve(1024);
  obs_result_.error.reserve(256);
  refused_why_.reserve(256);
  void_reason_.reserve(256);
  for (AbstractState* v : {&scratch_, &scratch2_, &expected_, &after_, &target_, &mid_, &deferred_, &near_state_, &last_state_,
                           &obs_result_.state})
    v->loc.reserve(n_);
  moved_.reserve(n_ + 1);
  moved1_.reserve(n_ + 1);
  todo_.reserve(n_ + 1);
  owner_.resize(L_);
  owner_d_.resize(L_);
  joints_.reserve(t_->dof);
  rest_joints_.reserve(t_->dof);
  runtime_pre_.reserve(t_->dof);
  start_joints_.reserve(t_->dof);
  anchor_.reserve(t_->dof);
  planned_.assign(kPlannedReserve, {});
  for (std::vector<double>& w : planned_) w.reserve(t_->dof);
  active_reason_.reserve(1024);
  std::size_t longest_path = kPlannedReserve;
  for (const WitnessPath& p : t_->paths) longest_path = std::max(longest_path, p.waypoints.size());
  cum_len_.reserve(longest_path);
  poses_.reserve(n_);
  reset();
}

void Executive::reset() {
  moves_ = 0;
  lost_ = false;
  observed_ = refused_ = false;
  refused_why_.clear();
  void_reason_.clear();
  since_confirmed_ = since_voided_ = false;
  since_moves_ = 0;
  active_ = Active{};
  last_t_ = -kInf;
  near_row_ = -2;
  pending_.reset();
  pending_motion_ = {};
  pending_pre_ = nullptr;
  pending_pre_q_ = {};
  runtime_pre_.clear();
  runtime_pre_object_ = ~0u;
  planned_n_ = 0;
  joints_.clear();
  poses_.clear();
  last_row_ = -1;
  repeats_ = 0;
  observed_since_next_ = progress_since_next_ = false;
  if (t_->initial_state < t_->states.size()) cur_ = t_->states[t_->initial_state];
  bool matched = true;
  q_ = step(t_->dfa.initial, letter(cur_), &matched);
  if (!matched) void_guarantee("the DFA has no edge for the initial state's letter", ~0u);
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

bool Executive::apply_into(const AbstractState& v, const Action& a, AbstractState& w) const {
  if (!detail_action_enabled(*t_, v, a)) return false;
  w = v;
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
  return true;
}

std::optional<AbstractState> Executive::apply(const AbstractState& v, const Action& a) const {
  AbstractState w;
  if (!apply_into(v, a, w)) return std::nullopt;
  return w;
}

int Executive::state_index(const AbstractState& v) const {
  if (!sym_.symmetric()) return lookup(v);
  // A query from outside the tick (any thread): its own copy of the scratch, where decide()
  // uses the executive's.
  const Symmetry sym(sym_);
  AbstractState c;
  std::vector<std::uint32_t> perm;
  sym.canonical(v, c, perm);
  return lookup(c);
}

int Executive::lookup(const AbstractState& v) const {
  auto it = std::lower_bound(index_.begin(), index_.end(), v,
                             [](const auto& e, const AbstractState& s) { return e.first < s; });
  if (it == index_.end() || it->first != v) return -1;
  return static_cast<int>(it->second);
}

void Executive::void_guarantee(const char* what, std::uint32_t object) {
  if (!lost_) {
    void_reason_.clear();
    if (object < n_) {
      put(void_reason_, "object ");
      put(void_reason_, t_->objects[object]);
      put(void_reason_, " ");
    }
    put(void_reason_, what);
    put(void_reason_, ": the game has no such change, the guarantee is void from here on");
  }
  lost_ = true;
  since_voided_ = true;
}

void Executive::feed(const AbstractState& v) {
  cur_ = v;
  bool matched = true;
  q_ = step(q_, letter(v), &matched);
  if (!matched) void_guarantee("the DFA had no edge for an observed letter", ~0u);
}

const ObserveResult& Executive::refuse(const char* prefix, const std::string* why) {
  ObserveResult& r = obs_result_;
  r.ok = false;
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  if (prefix) {
    r.error = prefix;
    if (why) r.error += *why;
  }
  refused_ = true;
  refused_why_ = r.error;
  return r;
}

const ObserveResult& Executive::observe_symbolic(const std::vector<int>& object_locs, EeObs ee) {
  if (object_locs.size() != n_) {
    const std::string m = "expected " + std::to_string(n_) + " object locations, got " + std::to_string(object_locs.size());
    return refuse(m.c_str(), nullptr);
  }
  scratch_.ee = ee;
  scratch_.loc.clear();
  for (int l : object_locs) {
    if (l < 0 || static_cast<std::uint64_t>(l) >= std::uint64_t{L_} + 1 + G_) {
      const std::string m = "object location code " + std::to_string(l) + " out of range 0.." + std::to_string(L_ + G_);
      return refuse(m.c_str(), nullptr);
    }
    scratch_.loc.push_back(static_cast<std::uint32_t>(l));
  }
  return observe_state(scratch_);
}

const ObserveResult& Executive::observe_state(const AbstractState& v) {
  std::string why;
  if (!detail_state_valid(*t_, v, &why)) return refuse("invalid abstract state: ", &why);
  joints_.clear();
  poses_.clear();
  return observe(v);
}

const ObserveResult& Executive::observe_continuous(const ContinuousObs& obs) {
  // γ gives valid states by construction (one object per location, one in the hand).
  if (!gamma(obs, scratch_, &obs_result_.error, owner_, owner_d_)) return refuse(nullptr, nullptr);
  joints_ = obs.joints;
  poses_ = obs.objects;
  return observe(scratch_);
}

const ObserveResult& Executive::observe_continuous(const ContinuousObs& obs, EeObs ee) {
  if (!gamma(obs, scratch_, &obs_result_.error, owner_, owner_d_)) return refuse(nullptr, nullptr);
  scratch_.ee = ee;
  std::string why;
  if (!detail_state_valid(*t_, scratch_, &why)) return refuse("invalid abstract state with the given end-effector: ", &why);
  joints_ = obs.joints;
  poses_ = obs.objects;
  return observe(scratch_);
}

// The state after `b` by the human moves that explain the object changes towards `v` (into
// `after`), the moved objects (into `moved`), and how many differences remain unexplained
// (docs/semantics.md "Human actions": objects move only between L and ELSE, never in or out
// of the hand). No allocation once the scratch vectors have their capacity.
namespace {
int explain(const AbstractState& b, const AbstractState& v, std::uint32_t L, AbstractState& after,
            std::vector<std::uint32_t>& moved) {
  int unexplained = 0;
  moved.clear();
  after = b;
  for (std::uint32_t i = 0; i < b.loc.size(); ++i) {
    if (b.loc[i] == v.loc[i]) continue;
    if (b.loc[i] <= L && v.loc[i] <= L) {
      moved.push_back(i);
      after.loc[i] = v.loc[i];
      after.ee = ee_after_move(after.ee, i, b.loc[i]);
    } else {
      ++unexplained;
    }
  }
  // The hand was at the pre-grasp of an object in ELSE that is still in ELSE but the hand
  // now hovers there aligned with nothing: the human moved it within ELSE (one move).
  if (after.ee.kind == EeKind::At && v.ee == Ee::hover(L, after.ee.grasp) && after.ee.object < b.loc.size() &&
      b.loc[after.ee.object] == L && v.loc[after.ee.object] == L) {
    moved.push_back(after.ee.object);
    std::sort(moved.begin(), moved.end());
    after.ee = ee_after_move(after.ee, after.ee.object, L);
  }
  if (after.ee != v.ee) ++unexplained;
  return unexplained;
}
}  // namespace

const ObserveResult& Executive::observe(const AbstractState& v) {
  ObserveResult& r = obs_result_;
  r.ok = true;
  r.error.clear();
  r.robot_action_confirmed = r.unexplained = false;
  r.human_moves = 0;
  r.state = v;
  observed_ = true;
  refused_ = false;
  observed_since_next_ = true;
  if (v == cur_) return r;  // nothing happened (the robot has not finished, the human passed)

  const bool have_expected = pending_ && apply_into(cur_, *pending_, expected_);
  const int u0 = explain(cur_, v, L_, after_, moved_);
  bool robot = false;
  if (have_expected) {
    const int u1 = explain(expected_, v, L_, scratch2_, moved1_);
    // Prefer "the robot has not acted yet" on ties: a hand seen between two configurations
    // does not confirm the action.
    if (std::pair(u1, moved1_.size()) < std::pair(u0, moved_.size())) {
      robot = true;
      moved_.swap(moved1_);
    }
  }
  if (robot) {
    feed(expected_);
    pending_.reset();
    r.robot_action_confirmed = true;
  }
  // Human moves one at a time, in object order, deferring a move whose target is still
  // occupied (e.g. two objects swapped); each intermediate state is a letter of the trace.
  todo_ = moved_;
  while (!todo_.empty()) {
    bool progress = false;
    for (std::size_t k = 0; k < todo_.size(); ++k) {
      const std::uint32_t i = todo_[k];
      const std::uint32_t target = v.loc[i];
      bool occupied = false;
      if (target < L_)
        for (std::uint32_t j = 0; j < n_; ++j) occupied = occupied || (j != i && cur_.loc[j] == target);
      if (occupied) continue;
      scratch2_ = cur_;
      scratch2_.loc[i] = target;
      scratch2_.ee = ee_after_move(scratch2_.ee, i, cur_.loc[i]);
      feed(scratch2_);
      ++moves_;
      ++r.human_moves;
      todo_.erase(todo_.begin() + static_cast<std::ptrdiff_t>(k));
      progress = true;
      break;
    }
    if (!progress) {  // a cycle of moves through occupied places: count them, one letter
      scratch2_ = cur_;
      for (std::uint32_t i : todo_) {
        scratch2_.ee = ee_after_move(scratch2_.ee, i, scratch2_.loc[i]);
        scratch2_.loc[i] = v.loc[i];
        ++moves_;
        ++r.human_moves;
      }
      todo_.clear();
      if (scratch2_.ee != v.ee || !detail_state_valid(*t_, scratch2_, nullptr)) scratch2_ = v;
      feed(scratch2_);
    }
  }
  if (cur_ != v) {
    // What is left: objects entering or leaving the hand without grab / drop (no move of
    // the game: the guarantee is void), or the hand somewhere the action did not lead (the
    // robot's own doing: the row of the new state still holds its bound).
    for (std::uint32_t i = 0; i < n_; ++i) {
      if (cur_.loc[i] == v.loc[i]) continue;
      r.unexplained = true;
      void_guarantee(v.loc[i] > L_ ? "entered the hand without a grab" : "left the hand without a drop", i);
      break;
    }
    if (letter(cur_) != letter(v)) feed(v);
    else cur_ = v;
  }
  if (pending_ && !apply_into(cur_, *pending_, expected_)) pending_.reset();
  if (r.robot_action_confirmed || (r.human_moves > 0 && !guarantee_lost())) progress_since_next_ = true;
  since_confirmed_ = since_confirmed_ || r.robot_action_confirmed;
  since_moves_ += r.human_moves;
  return r;
}

std::optional<AbstractState> Executive::classify(const ContinuousObs& obs, std::string* error) const {
  AbstractState v;
  if (!classify_into(obs, v, error)) return std::nullopt;
  return v;
}

bool Executive::classify_into(const ContinuousObs& obs, AbstractState& v, std::string* error) const {
  std::vector<int> owner(L_);  // local: classify may run on another thread than observe
  std::vector<double> owner_d(L_);
  return gamma(obs, v, error, owner, owner_d);
}

bool Executive::gamma(const ContinuousObs& obs, AbstractState& v, std::string* error, std::vector<int>& owner_,
                      std::vector<double>& owner_d_) const {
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
  // Physically impossible observations (docs/runtime.md "Refused observations").
  const bool have_box = ws_lo_[0] <= ws_hi_[0];
  for (std::uint32_t i = 0; i < n_ && have_box; ++i) {
    if (static_cast<int>(i) == obs.held_object) continue;
    const auto& p = obs.objects[i].xyz;
    if (p[2] > ws_hi_[2] + opt_.max_height_above_support)
      return fail("object " + t.objects[i] + " is seen " + fmt(p[2] - ws_hi_[2]) +
                  " m above the highest place it could stand on (max_height_above_support " +
                  fmt(opt_.max_height_above_support) + " m): a perception error, or the object is being carried " +
                  "(observe again when it is put down)");
    double out = 0;
    for (int k = 0; k < 3; ++k) out = std::max({out, ws_lo_[k] - p[k], p[k] - ws_hi_[k]});
    if (out > opt_.workspace_margin)
      return fail("object " + t.objects[i] + " is seen " + fmt(out) +
                  " m outside the box of the table's locations and Else samples (workspace_margin " +
                  fmt(opt_.workspace_margin) + " m): a perception error (wrong frame or units?)");
    for (std::uint32_t j = i + 1; j < n_; ++j) {
      if (static_cast<int>(j) == obs.held_object) continue;
      const double d = dist3(p, obs.objects[j].xyz);
      if (d < opt_.min_object_separation)
        return fail("objects " + t.objects[i] + " and " + t.objects[j] + " are seen " + fmt(d) +
                    " m apart (min_object_separation " + fmt(opt_.min_object_separation) +
                    " m): two objects cannot stand in one place; a perception error (one object seen twice?)");
    }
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

// The table's configuration a grab / drop is executed from: a drop's pre-place of its
// location; a grab's pre-grasp of the object's observed position (its location or the Else
// sample it stands on) when the object is within grasp_position_tolerance and
// grasp_angle_tolerance of that place (else its pre-grasp was planned at run time: none).
// The place an object stands at: its location, or in Else the nearest sample within whose
// tolerance its observed pose lies (nullptr: off every sample, or in the hand); p is the
// place's position index.
const PlaceGeom* Executive::standing_place(std::uint32_t code, const ObjPose& pose, std::uint32_t& p) const {
  const StrategyTable& t = *t_;
  p = code;
  if (code < L_) return &t.location_geom[code];
  if (code != L_) return nullptr;
  const PlaceGeom* place = nullptr;
  double bd = kInf;
  for (std::uint32_t s = 0; s < t.else_samples.size(); ++s) {
    const double di = dist3(pose.xyz, t.else_samples[s].xyz);
    if (di <= t.else_samples[s].tolerance && di < bd) bd = di, p = L_ + s, place = &t.else_samples[s];
  }
  return place;
}

const GraspConfig* Executive::gripper_config(const Action& a) const {
  const StrategyTable& t = *t_;
  if (joints_.empty() || t.dof == 0) return nullptr;
  if (a.kind == ActionKind::Drop) return a.location < L_ ? find_config(t, a.location, a.grasp, a.object) : nullptr;
  if (a.kind != ActionKind::Grab || a.object >= n_ || a.object >= poses_.size() || a.object >= cur_.loc.size())
    return nullptr;
  const ObjPose& pose = poses_[a.object];
  std::uint32_t p = 0;
  const PlaceGeom* place = standing_place(cur_.loc[a.object], pose, p);
  if (!place || !within_grasp_tolerances(place->xyz, place->quat, pose)) return nullptr;
  return find_config(t, p, a.grasp, a.object);
}

bool Executive::within_grasp_tolerances(const std::array<double, 3>& xyz, const std::array<double, 4>& quat,
                                        const ObjPose& pose) const {
  return dist3(xyz, pose.xyz) <= opt_.grasp_position_tolerance &&
         rotation_angle(quat, pose.quat) <= opt_.grasp_angle_tolerance;
}

int Executive::table_index(const AbstractState& v) {
  if (!sym_.symmetric()) return lookup(v);
  sym_.canonical(v, canon_, perm_);  // decide()'s scratch: it recomputes them
  return lookup(canon_);
}

std::span<const double> Executive::runtime_pre_for(const Action& a) const {
  if (a.kind != ActionKind::Grab || a.object != runtime_pre_object_ || a.grasp != runtime_pre_grasp_ ||
      a.object >= poses_.size() || a.object >= cur_.loc.size() || cur_.loc[a.object] != L_ ||
      runtime_pre_.size() != joints_.size())
    return {};
  if (!within_grasp_tolerances(runtime_pre_pose_.xyz, runtime_pre_pose_.quat, poses_[a.object]))
    return {};  // the object was moved since: that pre-grasp is no longer its
  return runtime_pre_;
}

// The witness of row r for this situation (docs/runtime.md "Motions"): it must end at the
// configuration the action's target asks for (transit: the pre-grasp of the object's
// observed position; transfer: the pre-place of the location) and start at the joints.
void Executive::choose_motion(const Row& r, const Action& a, Decision& d) {
  const StrategyTable& t = *t_;
  d.path = -1;
  d.motion = {};
  d.plan = PlanRequest{};
  pending_pre_ = nullptr;
  pending_pre_q_ = {};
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
    sep(d.reason);
    put(d.reason, t.objects[a.object]);
    put(d.reason, why);
  };
  switch (a.kind) {
    case ActionKind::Transit: {
      if (a.object >= poses_.size()) break;  // poses unknown (after action_done): any witness to the row's target
      const ObjPose& pose = poses_[a.object];
      std::uint32_t p = 0;
      const PlaceGeom* place = standing_place(cur_.loc[a.object], pose, p);
      if (!place) return need_target(" is at an Else pose that is no sample: plan a transit to its pre-grasp there");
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
    case ActionKind::Drop: {
      // No witness: the grab / drop is executed from its pre-grasp (pre-place). An arm that is
      // not there (a motion replaced part-way, docs/runtime.md "The tick model") is first
      // brought there: a Connect to that configuration. For an object at an off-sample
      // Else pose that is the pre-grasp the confirmed transit to it was planned to, if the
      // object has stayed there; without one the caller's arm is trusted to be at it.
      // The run-time pre-grasp comes first: near an Else sample's tolerance the noisy pose
      // may be in it on one tick and out of it on the next, and the arm is already there.
      const std::span<const double> runtime_q = runtime_pre_for(a);
      const GraspConfig* pre = runtime_q.empty() ? gripper_config(a) : nullptr;
      pending_pre_ = pre;
      const std::span<const double> pre_q = pre ? std::span<const double>(pre->q) : runtime_q;
      pending_pre_q_ = pre_q;
      if (pre_q.empty()) return;
      const double gap = jdist(std::span<const double>(joints_), pre_q);
      if (gap <= t.joint_tolerance + opt_.joint_hysteresis) return;
      plan.kind = PlanKind::Connect;
      plan.target = pre_q;
      plan.start_gap = gap;
      sep(d.reason);
      put(d.reason, "the arm is ");
      put_num(d.reason, gap);
      put(d.reason, a.kind == ActionKind::Grab ? " rad (max-norm) from the pre-grasp of " : " rad (max-norm) from the pre-place of ");
      put(d.reason, a.kind == ActionKind::Grab ? t.objects[a.object] : t.locations[a.location]);
      put(d.reason, " (joint_tolerance ");
      put_num(d.reason, t.joint_tolerance);
      put(d.reason, " + joint_hysteresis ");
      put_num(d.reason, opt_.joint_hysteresis);
      put(d.reason, a.kind == ActionKind::Grab ? "): plan a motion to plan.target, then grab there"
                                               : "): plan a motion to plan.target, then drop there");
      return;
    }
  }
  if (r.paths.empty()) {
    if (target && jdist(joints_, target->q) > t.joint_tolerance) {
      plan.kind = PlanKind::Connect;
      plan.target = target->q;
      plan.start_gap = jdist(joints_, target->q);
      sep(d.reason);
      put(d.reason, "the row has no witness motion: plan one to the target configuration");
    } else if (target) {
      // The target is where the arm already is (within joint_tolerance): a motion of one
      // waypoint, the target configuration (docs/runtime.md "Motions").
      d.motion = std::span<const std::vector<double>>(&target->q, 1);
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
    sep(d.reason);
    put(d.reason, "no witness motion of the row ends at the target configuration (");
    if (target && target->position >= L_) {
      put(d.reason, "Else sample ");
      put_uint(d.reason, target->position - L_);
    } else {
      put(d.reason, "a location");
    }
    put(d.reason, "): plan a motion to plan.target");
    return;
  }
  d.path = best;
  d.motion = t.paths[static_cast<std::size_t>(best)].waypoints;
  if (best_gap > t.joint_tolerance + opt_.joint_hysteresis) {
    plan.kind = PlanKind::Connect;
    plan.start_gap = best_gap;
    sep(d.reason);
    put(d.reason, "the arm is ");
    put_num(d.reason, best_gap);
    put(d.reason, " rad (max-norm) from the start of the witness motion (joint_tolerance ");
    put_num(d.reason, t.joint_tolerance);
    put(d.reason, " + joint_hysteresis ");
    put_num(d.reason, opt_.joint_hysteresis);
    put(d.reason, "): plan a connecting motion to its start");
  }
}

// When the hand counts as ELSE, say how far the joints are from the configurations γ could
// have recognised — only those: with the hand empty home and the pre-grasps, holding the
// pre-places of its grasp at locations (an object picked from Else is held at ELSE by the
// game wherever the arm is: nothing to explain). Never "outside" a tolerance it is within.
void Executive::explain_else_hand(Decision& d) const {
  const StrategyTable& t = *t_;
  if (cur_.ee.kind != EeKind::Else || joints_.empty() || t.dof == 0) return;
  int held = -1;
  for (std::uint32_t i = 0; i < n_; ++i)
    if (cur_.loc[i] > L_) held = static_cast<int>(i);
  double best = kInf;
  const char* what = "home";
  const GraspConfig* cfg = nullptr;
  if (held < 0) {
    best = jdist(joints_, t.home);
    for (const GraspConfig& c : t.grasp_configs)
      if (const double dd = jdist(joints_, c.q); dd < best) best = dd, what = "a pre-grasp configuration", cfg = &c;
  } else {
    const std::uint32_t g = cur_.loc[static_cast<std::size_t>(held)] - L_ - 1;
    for (const GraspConfig& c : t.grasp_configs) {
      if (c.position >= L_ || c.grasp != g || (c.object != kAnyObject && c.object != static_cast<std::uint32_t>(held)))
        continue;
      if (const double dd = jdist(joints_, c.q); dd < best) best = dd, what = "the pre-place of ", cfg = &c;
    }
    if (!cfg) return;
  }
  if (best > 10 * std::max(t.joint_tolerance, 0.01)) return;
  sep(d.reason);
  put(d.reason, "the hand counts as ELSE: the joints are ");
  put_num(d.reason, best);
  put(d.reason, " rad (max-norm) from ");
  put(d.reason, what);
  if (held >= 0 && cfg) put(d.reason, t.locations[cfg->position]);
  if (best > t.joint_tolerance) {
    put(d.reason, ", outside joint_tolerance ");
    put_num(d.reason, t.joint_tolerance);
  } else {
    put(d.reason, ", within joint_tolerance ");
    put_num(d.reason, t.joint_tolerance);
    put(d.reason, ", but it is not the configuration of the object standing there (or no object stands there)");
  }
}

int Executive::lookup_row(int s, std::uint32_t q, long h_left, RowMatch* match) const {
  if (!sym_.symmetric()) return lookup_row(s, q, h_left, match, cur_);
  const Symmetry sym(sym_);  // as in state_index: its own scratch
  AbstractState c;
  std::vector<std::uint32_t> perm;
  sym.canonical(cur_, c, perm);
  return lookup_row(s, q, h_left, match, c);
}

int Executive::lookup_row(int s, std::uint32_t q, long h_left, RowMatch* match, const AbstractState& look) const {
  const StrategyTable& t = *t_;
  RowMatch m = RowMatch::None;
  int row = -1;
  if (s >= 0) {
    const auto [first, last] = row_range(t, static_cast<std::uint32_t>(s), q);
    if (first != last) {
      if (h_left < 0) {
        row = static_cast<int>(first);  // the least h: closest to what is left
        m = RowMatch::LowerH;
      } else if (const Row* r = find_row(t, static_cast<std::uint32_t>(s), q, static_cast<std::uint32_t>(h_left))) {
        row = static_cast<int>(r - t.rows.data());
        m = RowMatch::Exact;
      } else {
        for (std::size_t i = first; i < last; ++i)  // sorted by h: the least h' > h
          if (static_cast<long>(t.rows[i].h) > h_left) {
            row = static_cast<int>(i);
            m = RowMatch::HigherH;
            break;
          }
        if (row < 0) {
          row = static_cast<int>(last) - 1;
          m = RowMatch::LowerH;
        }
      }
    }
  }
  if (row < 0 && q < rows_by_q_.size()) {  // not in the table: the nearest state with this q whose action is enabled here
    std::tuple<std::size_t, long, double, std::size_t> best{~std::size_t{0}, 0, 0, 0};
    for (std::uint32_t i : rows_by_q_[q]) {
      const Row& r = t.rows[i];
      const AbstractState& w = t.states[r.state];
      std::size_t ham = w.ee == look.ee ? 0 : 1;
      for (std::size_t j = 0; j < n_; ++j) ham += w.loc[j] != look.loc[j] ? 1 : 0;
      const std::tuple<std::size_t, long, double, std::size_t> score{ham, std::labs(static_cast<long>(r.h) - h_left),
                                                                      r.value, i};
      if (row >= 0 && !(score < best)) continue;
      if (!detail_action_enabled(t, look, r.action)) continue;
      best = score, row = static_cast<int>(i);
    }
    if (row >= 0) m = RowMatch::Nearest;
  }
  if (match) *match = m;
  return row;
}

void Executive::set_reason_not_guaranteed(Decision& d, long h_left) const {
  sep(d.reason);
  if (h_left < 0) {
    put(d.reason, "humans moved ");
    put_uint(d.reason, moves_);
    put(d.reason, " times, more than k = ");
    put_uint(d.reason, t_->human_moves);
  } else if (lost_) {
    put(d.reason, void_reason_);
  } else if (d.match == RowMatch::LowerH) {
    put(d.reason, "no row for this many human moves left; using the row with the nearest h");
  } else {
    put(d.reason, "the state is not in the table; using the nearest state's row");
  }
}

const Decision& Executive::decide(bool count_repeats) {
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
  d.confirmed = since_confirmed_;
  d.new_human_moves = since_moves_;
  d.guarantee_voided = since_voided_;
  d.progress = d.elapsed = d.tube_distance = 0;
  since_confirmed_ = since_voided_ = false;
  since_moves_ = 0;
  pending_.reset();
  pending_motion_ = {};
  pending_pre_ = nullptr;
  pending_pre_q_ = {};
  if (refused_) {
    d.status = DecisionStatus::ObservationRefused;
    put(d.reason, "the last observation was refused (");
    put(d.reason, refused_why_);
    put(d.reason, "): the state is not known to be the current one; observe again");
    return d;
  }
  if (!observed_) {
    d.status = DecisionStatus::NotObserved;
    put(d.reason, "no observation accepted yet: observe (or tick) before asking for a decision");
    return d;
  }
  if (q_ < t.dfa.num_states && t.dfa.accepting[q_]) {
    d.status = DecisionStatus::Done;
    d.guaranteed = !guarantee_lost();
    put(d.reason, "the task is complete (accepting DFA state)");
    last_row_ = -1;
    return d;
  }
  const long h_left = static_cast<long>(t.human_moves) - static_cast<long>(moves_);
  // A table with orbits has canonical rows (docs/semantics.md "Symmetry"): look up the
  // canonical form of the state and map the row's action back to real objects (inv_).
  if (sym_.symmetric()) {
    sym_.canonical(cur_, canon_, perm_);
    for (std::uint32_t i = 0; i < perm_.size() && i < inv_.size(); ++i) inv_[perm_[i]] = i;
  }
  const AbstractState& look = sym_.symmetric() ? canon_ : cur_;
  const int s = lookup(look);
  int row = -1;
  if (s >= 0) {
    row = lookup_row(s, q_, h_left, &d.match, look);
  } else if (near_row_ != -2 && near_q_ == q_ && near_h_ == h_left && near_state_ == cur_) {
    row = near_row_, d.match = near_match_;  // the same off-table state as last time
  } else {
    row = lookup_row(s, q_, h_left, &d.match, look);
    near_state_ = cur_, near_q_ = q_, near_h_ = h_left, near_row_ = row, near_match_ = d.match;
  }
  if (row < 0) {
    d.status = DecisionStatus::NoAction;
    put(d.reason, s < 0 ? "the state is not in the table and no row with this DFA state applies"
                        : "no row for this state and DFA state (the task may no longer be completable)");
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

  if (count_repeats) {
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
      put(d.reason, d.name);
      put(d.reason, " was decided ");
      put_uint(d.reason, repeats_ + 1);
      put(d.reason, " times in the same state and DFA state and the observations after it showed no progress: its "
                    "motion does not reach what the table expects (check the executed motion and perception)");
      return d;
    }
  }

  choose_motion(r, act, d);  // may set plan and a reason
  if (d.plan.kind != PlanKind::None) {
    d.status = DecisionStatus::NeedsPlanning;
  } else {
    d.status = d.guaranteed ? DecisionStatus::Ok : DecisionStatus::NotGuaranteed;
  }
  if (!d.guaranteed) set_reason_not_guaranteed(d, h_left);
  if (d.status != DecisionStatus::Ok) explain_else_hand(d);
  pending_ = act;
  pending_motion_ = d.motion;
  return d;
}

const Decision& Executive::next() {
  active_.on = false;  // next() and tick() are two ways of driving; the last one wins
  return decide(true);
}

bool Executive::action_done() {
  if (!pending_) return false;
  const Action a = *pending_;
  const bool ok = apply_into(cur_, a, scratch2_);
  pending_.reset();
  if (!ok) return false;
  // The arm is where the successor says (docs/runtime.md "Observations"): at the end of the
  // witness motion; grab and drop return to the pre-grasp. No stale joints for the next
  // motion: if the end is not known (a planned motion), the joints are forgotten.
  if (a.kind == ActionKind::Transit || a.kind == ActionKind::Transfer) {
    if (!pending_motion_.empty() && !joints_.empty() && pending_motion_.back().size() == joints_.size())
      joints_ = pending_motion_.back();
    else
      joints_.clear();
  }
  if (a.kind == ActionKind::Drop && a.object < poses_.size() && a.location < L_)
    poses_[a.object] = {t_->location_geom[a.location].xyz, t_->location_geom[a.location].quat};
  pending_motion_ = {};
  active_.on = false;
  feed(scratch2_);
  since_confirmed_ = true;
  progress_since_next_ = true;
  return true;
}

// ---- the tick model (docs/runtime.md "The tick model")

const Decision& Executive::tick(const ContinuousObs& obs, double t) { return tick_impl(obs, nullptr, t); }
const Decision& Executive::tick(const ContinuousObs& obs, EeObs ee, double t) { return tick_impl(obs, &ee, t); }

// The max-norm distance of the joints from the active motion (the segment points nearest in
// the Euclidean sense) and the fraction of its length (Euclidean) there. Searched from the
// segment of the last tick on (a window of 8), the whole motion if the window is not within
// tube_radius; no allocation.
Executive::OnMotion Executive::locate(std::span<const std::vector<double>> m) {
  OnMotion best{kInf, 0};
  if (m.empty() || cum_len_.size() != m.size()) return best;
  const double total = cum_len_.back();
  if (m.size() == 1 || total == 0) return {jdist(std::span<const double>(joints_), std::span<const double>(m.back())), 1.0};
  constexpr std::size_t kMaxDof = 64;
  std::array<double, kMaxDof> p{};
  std::size_t best_k = active_.segment;
  auto on_segment = [&](std::size_t k) -> OnMotion {
    const auto& a = m[k];
    const auto& b = m[k + 1];
    const std::size_t dof = std::min({a.size(), b.size(), joints_.size(), kMaxDof});
    double l2 = 0, dot = 0;
    for (std::size_t j = 0; j < dof; ++j) {
      const double ab = b[j] - a[j];
      l2 += ab * ab;
      dot += (joints_[j] - a[j]) * ab;
    }
    const double s = l2 > 0 ? std::clamp(dot / l2, 0.0, 1.0) : 0.0;
    for (std::size_t j = 0; j < dof; ++j) p[j] = a[j] + s * (b[j] - a[j]);
    return {jdist(std::span<const double>(joints_).first(dof), std::span<const double>(p.data(), dof)),
            (cum_len_[k] + s * (cum_len_[k + 1] - cum_len_[k])) / total};
  };
  // Among the segments within `tie` of the nearest, the one whose point is nearest along the
  // motion to the last progress (a step back counting twice): a motion that comes back near
  // itself (out and back, as a connecting motion to a witness that starts next to where the
  // arm was) is not taken for its return while the arm is on its way out, nor the other way
  // round (found in tick mode with 2 mrad joint noise: 96 % progress at the start, then
  // Stalled for lack of progress beyond it). The distance reported is the nearest.
  const double tie = std::max(0.005, opt_.joint_hysteresis);
  const double prev = active_.last_progress;
  auto scan = [&](std::size_t from, std::size_t to) {
    to = std::min(to, m.size() - 1);
    double nearest = kInf;
    for (std::size_t k = from; k < to; ++k) nearest = std::min(nearest, on_segment(k).distance);
    double pick_cost = kInf, pick_progress = 0;
    std::size_t pick_k = best_k;
    for (std::size_t k = from; k < to; ++k) {
      const OnMotion o = on_segment(k);
      if (o.distance > nearest + tie) continue;
      const double cost = std::fabs(o.progress - prev) + std::max(0.0, prev - o.progress);
      if (cost < pick_cost) pick_cost = cost, pick_progress = o.progress, pick_k = k;
    }
    if (nearest < best.distance || best.distance > opt_.tube_radius) best = {nearest, pick_progress}, best_k = pick_k;
  };
  const std::size_t from = active_.segment > 0 ? active_.segment - 1 : 0;
  scan(from, from + 8);
  if (best.distance > opt_.tube_radius) scan(0, m.size());
  active_.segment = best_k;
  active_.last_progress = best.progress;
  return best;
}

const Decision& Executive::begin(double t, int held) {
  const Decision& d = decision_;
  active_.on = false;
  if (d.status != DecisionStatus::Ok && d.status != DecisionStatus::NotGuaranteed &&
      d.status != DecisionStatus::NeedsPlanning)
    return d;
  if (!apply_into(cur_, d.action, target_)) return d;
  active_ = Active{};
  active_.on = true;
  active_.action = d.action;
  active_.first = d.status;
  active_.t0 = t;
  active_.held_at_start = held;
  start_joints_ = joints_;
  // A grab / drop is confirmed at its pre-grasp (pre-place), where the arm goes before the
  // gripper acts and returns to after; without a table configuration (a pre-grasp planned
  // at run time) where it was decided.
  const bool gripper = d.action.kind == ActionKind::Grab || d.action.kind == ActionKind::Drop;
  if (gripper && pending_pre_q_.size() == joints_.size()) rest_joints_.assign(pending_pre_q_.begin(), pending_pre_q_.end());
  else rest_joints_ = joints_;
  planned_n_ = 0;
  active_.at_pre = gripper && jdist(joints_, rest_joints_) <= t_->joint_tolerance + opt_.joint_hysteresis;
  active_reason_ = d.reason;
  active_target_ = d.status == DecisionStatus::NeedsPlanning ? d.plan.target : std::span<const double>{};
  active_.pose = d.plan.pose;
  measure(d.motion);
  return d;
}

void Executive::measure(std::span<const std::vector<double>> m) {
  cum_len_.clear();
  double len = 0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (k > 0) {
      double l2 = 0;
      for (std::size_t j = 0; j < m[k].size() && j < m[k - 1].size(); ++j)
        l2 += (m[k][j] - m[k - 1][j]) * (m[k][j] - m[k - 1][j]);
      len += std::sqrt(l2);
    }
    cum_len_.push_back(len);
  }
}

std::span<const std::vector<double>> Executive::tracked_motion() const {
  if (active_.reported) return {planned_.data(), planned_n_};
  if (active_.first == DecisionStatus::NeedsPlanning) return {};
  return pending_motion_;
}

bool Executive::set_planned_motion(const double* waypoints, std::size_t n, std::size_t dof) {
  if (!active_.on || !pending_ || active_.first != DecisionStatus::NeedsPlanning || n == 0 || !waypoints ||
      dof != t_->dof || dof == 0)
    return false;
  for (std::size_t k = 0; k < n * dof; ++k)
    if (!std::isfinite(waypoints[k])) return false;
  if (planned_.size() < n) planned_.resize(n);  // beyond kPlannedReserve: allocates (once)
  for (std::size_t k = 0; k < n; ++k) planned_[k].assign(waypoints + k * dof, waypoints + (k + 1) * dof);
  track_planned(n);
  return true;
}

// The first n entries of planned_ are the reported path: track it from its start.
void Executive::track_planned(std::size_t n) {
  planned_n_ = n;
  active_.reported = true;
  active_.segment = 0;
  active_.best_progress = 0;
  active_.last_progress = 0;
  active_.t_progress = std::max(active_.t_progress, last_t_);
  measure(tracked_motion());
}

bool Executive::set_planned_motion(std::span<const std::vector<double>> path) {
  if (!active_.on || !pending_ || active_.first != DecisionStatus::NeedsPlanning || path.empty()) return false;
  for (const std::vector<double>& w : path)
    if (w.size() != t_->dof || !all_finite(w)) return false;
  if (planned_.size() < path.size()) planned_.resize(path.size());
  for (std::size_t k = 0; k < path.size(); ++k) planned_[k].assign(path[k].begin(), path[k].end());
  track_planned(path.size());
  return true;
}

const Decision& Executive::start_action(double t, int held) {
  decide(false);
  return begin(t, held);
}

// A refused tick: the decision says so and why, the action in progress (if any) is kept
// for the next accepted tick.
namespace {
void refused_status(Decision& d, const std::string& why) {
  d.status = DecisionStatus::ObservationRefused;
  d.reason.clear();
  put(d.reason, "the last observation was refused (");
  put(d.reason, why);
  put(d.reason, "): the state is not known to be the current one; observe again");
}
}  // namespace

const Decision& Executive::tick_impl(const ContinuousObs& obs, const EeObs* ee, double t) {
  bool bad = true;
  if (!(t >= last_t_) || !std::isfinite(t)) {
    obs_result_.error.clear();
    put(obs_result_.error, "the time of the tick is not finite or earlier than the last one (");
    put_num(obs_result_.error, t);
    put(obs_result_.error, " s): give a monotonic clock");
    refuse(nullptr, nullptr);
  } else if (!gamma(obs, scratch_, &obs_result_.error, owner_, owner_d_)) {
    refuse(nullptr, nullptr);
  } else if (ee && (scratch_.ee = *ee, !detail_state_valid(*t_, scratch_, nullptr))) {
    refuse("invalid abstract state with the given end-effector", nullptr);
  } else {
    bad = false;
  }
  if (bad) {
    if (!active_.on) return decide(false);
    refused_status(decision_, refused_why_);
    return decision_;
  }
  last_t_ = t;
  refused_ = false;
  joints_ = obs.joints;
  poses_ = obs.objects;
  if (!active_.on || !pending_) {
    observe(scratch_);
    return start_action(t, obs.held_object);
  }
  const StrategyTable& tab = *t_;
  const Action a = active_.action;
  const bool gripper_action = a.kind == ActionKind::Grab || a.kind == ActionKind::Drop;
  const double jt = tab.joint_tolerance;
  const double from_rest = rest_joints_.empty() ? 0.0 : jdist(joints_, rest_joints_);
  const double from_start = start_joints_.empty() ? 0.0 : jdist(joints_, start_joints_);
  // Arrival: the successor observed, and the arm at the end of the motion (within
  // joint_hysteresis, at least 0.01 rad, of its last waypoint: the next motion starts there)
  // or, for grab / drop, back within joint_tolerance of its pre-grasp / pre-place (the
  // gripper changed).
  const std::span<const std::vector<double>> motion = tracked_motion();
  const double grip_tol = jt + opt_.joint_hysteresis;  // a grab / drop at its pre-grasp (as γ's AT)
  bool at_end = true;
  if (gripper_action) {
    at_end = from_rest <= grip_tol;
  } else if (!motion.empty()) {  // a witness or a reported planned motion: at its last waypoint
    at_end = jdist(std::span<const double>(joints_), std::span<const double>(motion.back())) <=
             std::max(opt_.joint_hysteresis, 0.01);
  } else if (active_.first == DecisionStatus::NeedsPlanning) {
    // An unreported planned motion: at the requested target configuration, or, for a
    // pre-grasp planned at run time (no target: γ knows no configuration there), where the
    // caller says the hand is (tick(obs, ee, t)). Not γ's AT at an Else sample's pre-grasp
    // the arm passes on its way (the object is off that sample by more than the grasp
    // tolerances: that is why it was planned).
    at_end = !active_target_.empty() ? jdist(std::span<const double>(joints_), active_target_) <= grip_tol : ee != nullptr;
  }
  // The successor reached, possibly with human moves since (e.g. the object moved away just
  // as the arm arrived at its pre-grasp: the robot's action happened, then the human's move,
  // which leaves the hand hovering there, docs/semantics.md): observe() counts them.
  if (at_end && (scratch_ == target_ || explain(target_, scratch_, L_, after_, moved1_) == 0)) {
    if (a.kind == ActionKind::Transit && active_.first == DecisionStatus::NeedsPlanning && active_target_.empty() &&
        a.object < poses_.size()) {
      // A transit to a pre-grasp planned at run time: where it ended (the reported motion's
      // last waypoint, else the joints) is that object's pre-grasp while it stays there.
      const std::span<const double> end =
          motion.empty() ? std::span<const double>(joints_) : std::span<const double>(motion.back());
      runtime_pre_.assign(end.begin(), end.end());
      runtime_pre_object_ = a.object;
      runtime_pre_grasp_ = a.grasp;
      runtime_pre_pose_ = poses_[a.object];
    }
    observe(scratch_);
    return start_action(t, obs.held_object);
  }
  // Mid-action view: the hand still counts where it was, the gripper's object where it was
  // (grab: in the hand once closed; drop: anywhere once released); anything else that
  // changed is the world's (human moves, unexplained changes).
  mid_ = scratch_;
  mid_.ee = cur_.ee;
  for (std::uint32_t i = 0; i < n_; ++i)  // a human moving the object the hand is aligned with: HOVER
    if (mid_.loc[i] != cur_.loc[i] && mid_.loc[i] <= L_ && cur_.loc[i] <= L_) mid_.ee = ee_after_move(mid_.ee, i, cur_.loc[i]);
  if (a.kind == ActionKind::Grab && mid_.loc[a.object] == target_.loc[a.object]) mid_.loc[a.object] = cur_.loc[a.object];
  if (a.kind == ActionKind::Drop && mid_.loc[a.object] <= L_) mid_.loc[a.object] = cur_.loc[a.object];
  Decision& d = decision_;
  bool decided = false;
  // A change the game allows only after the action — e.g. an object put where the arm has
  // just left, where the hand still counts: no node of the game has the hand there with
  // it — that the game has after it (the action's successor with the same changes) waits
  // for the arrival, which counts it (above). Deciding on it now would ask the nearest
  // row, not guaranteed (found by `rsc simulate --tick-rate` on a generated shelf scene).
  bool after_the_action = false;
  if (mid_ != cur_ && !gripper_action && table_index(mid_) < 0) {
    deferred_ = target_;
    for (std::uint32_t i = 0; i < n_; ++i)
      if (i != a.object && scratch_.loc[i] != cur_.loc[i]) deferred_.loc[i] = scratch_.loc[i];
    after_the_action = deferred_ != target_ && table_index(deferred_) >= 0;
  }
  if (mid_ != cur_ && !after_the_action) {
    const std::span<const std::vector<double>> old_motion = pending_motion_;
    const int old_path = d.path;
    observe(mid_);
    decide(false);
    decided = true;
    const bool same_action = (d.status == DecisionStatus::Ok || d.status == DecisionStatus::NotGuaranteed ||
                              d.status == DecisionStatus::NeedsPlanning) &&
                             d.action == a;
    // The same end: a grab's / drop's pre-grasp (pre-place) follows from the action; a
    // motion ends at its witness's last waypoint, else at the requested target, else (a
    // pre-grasp planned at run time) where the object stands, which must not have moved.
    bool same_end = gripper_action;  // (no motion: the pre-grasp / pre-place is the action's)
    if (!gripper_action) {
      const std::span<const double> old_end =
          !old_motion.empty() ? std::span<const double>(old_motion.back()) : active_target_;
      const std::span<const double> new_end =
          !d.motion.empty() ? std::span<const double>(d.motion.back()) : d.plan.target;
      if (!old_end.empty() && !new_end.empty()) same_end = jdist(old_end, new_end) <= jt;
      else if (old_end.empty() && new_end.empty())
        same_end = within_grasp_tolerances(active_.pose.xyz, active_.pose.quat, d.plan.pose);
    }
    const bool at_rest = !active_.moved && from_start <= jt;
    if (at_rest || !same_action || !same_end || !apply_into(cur_, a, target_)) return begin(t, obs.held_object);
    // The same action to the same end: it goes on (its start time and progress kept).
    d.motion = old_motion;
    d.path = old_path;
    pending_motion_ = old_motion;
    if (d.status == DecisionStatus::NeedsPlanning && active_.first != DecisionStatus::NeedsPlanning)
      d.plan = PlanRequest{};  // the gap is the arm on its way, not a missing motion
  }
  // In progress.
  d.elapsed = t - active_.t0;
  d.guaranteed = d.guaranteed && !guarantee_lost();
  if (!decided) {
    d.confirmed = since_confirmed_;
    d.new_human_moves = since_moves_;
    d.guarantee_voided = since_voided_;
    since_confirmed_ = since_voided_ = false;
    since_moves_ = 0;
  }
  const bool gripper_changed = obs.held_object != active_.held_at_start;
  if (!active_.moved && from_start <= jt && !gripper_changed) {  // at rest: the decision as it was made
    d.status = active_.first;
    if (d.status == DecisionStatus::Ok && !d.guaranteed) d.status = DecisionStatus::NotGuaranteed;
    d.progress = 0;
    d.tube_distance = 0;
    d.reason = active_reason_;
    if (!d.guaranteed && active_.first == DecisionStatus::Ok)
      set_reason_not_guaranteed(d, static_cast<long>(tab.human_moves) - static_cast<long>(moves_));
    return d;
  }
  if (!active_.moved) {
    active_.moved = true;
    active_.t_moved = active_.t_progress = active_.t_anchor = t;
    active_.best_progress = 0;
    active_.t_at_pre = t;  // action_timeout counts from leaving the rest (or reaching the pre-grasp)
    anchor_ = joints_;
  }
  // A grab / drop starts at its pre-grasp (pre-place): until the arm has been there (a
  // connecting motion first, when it was decided away from it) it is judged as a motion.
  if (gripper_action && !active_.at_pre && (from_rest <= grip_tol || gripper_changed))
    active_.at_pre = true, active_.t_at_pre = t;
  d.reason.clear();
  d.status = DecisionStatus::Executing;
  const bool motion_phase = !gripper_action || !active_.at_pre;
  if (motion_phase && !motion.empty()) {  // a witness, or a reported planned motion
    const OnMotion on = locate(motion);
    d.progress = on.progress;
    d.tube_distance = on.distance;
    if (on.progress > active_.best_progress + 0.01) active_.best_progress = on.progress, active_.t_progress = t;
    if (on.distance > opt_.tube_radius) {
      d.status = DecisionStatus::Diverged;
      put(d.reason, "the arm is ");
      put_num(d.reason, on.distance);
      put(d.reason, " rad (max-norm) from the commanded motion, outside tube_radius ");
      put_num(d.reason, opt_.tube_radius);
      put(d.reason, ", near ");
      put_num(d.reason, 100 * on.progress);
      put(d.reason, " % of it: stop, or bring the arm back onto the motion");
    } else if (t - active_.t_progress > opt_.stall_timeout) {
      d.status = DecisionStatus::Stalled;
      put(d.reason, "no progress along the motion for ");
      put_num(d.reason, t - active_.t_progress);
      put(d.reason, " s (stall_timeout ");
      put_num(d.reason, opt_.stall_timeout);
      put(d.reason, " s) at ");
      put_num(d.reason, 100 * on.progress);
      put(d.reason, " % of it");
      if (on.progress > 0.99) put(d.reason, ": the arm is at the end but the action's successor is not observed");
    }
  } else if (motion_phase) {
    // A motion planned at run time that was not reported (set_planned_motion), or the way
    // to a grab's / drop's pre-grasp: judged by the arm moving, not by a fixed timer.
    d.tube_distance = 0;
    d.progress = 0;
    if (!gripper_action && !d.motion.empty() && cum_len_.size() == d.motion.size()) {
      const OnMotion on = locate(d.motion);
      if (on.distance <= opt_.tube_radius) d.progress = on.progress, d.tube_distance = on.distance;
    }
    const double eps = std::max(0.01, 2 * opt_.joint_hysteresis);
    if (jdist(joints_, anchor_) > eps) {
      anchor_ = joints_;
      active_.t_anchor = t;
    } else if (t - active_.t_anchor > opt_.stall_timeout) {
      d.status = DecisionStatus::Stalled;
      put(d.reason, "the arm has not moved by ");
      put_num(d.reason, eps);
      put(d.reason, " rad for ");
      put_num(d.reason, t - active_.t_anchor);
      put(d.reason, " s (stall_timeout ");
      put_num(d.reason, opt_.stall_timeout);
      if (gripper_action) {
        put(d.reason, " s) on its way to the action's pre-grasp / pre-place, ");
        put_num(d.reason, from_rest);
        put(d.reason, " rad (max-norm) from it");
      } else {
        put(d.reason, " s) on a planned motion the executive does not know (report it: set_planned_motion)");
      }
    }
  } else {  // grab / drop at its pre-grasp: the gripper
    d.tube_distance = 0;
    d.progress = gripper_changed ? 0.5 : 0.0;
    if (t - active_.t_at_pre > opt_.action_timeout) {
      d.status = DecisionStatus::Stalled;
      put(d.reason, d.name);
      put(d.reason, " is not confirmed ");
      put_num(d.reason, t - active_.t_at_pre);
      put(d.reason, " s after the arm reached its pre-grasp / pre-place (action_timeout ");
      put_num(d.reason, opt_.action_timeout);
      put(d.reason, " s)");
    }
  }
  if (!d.guaranteed) set_reason_not_guaranteed(d, static_cast<long>(tab.human_moves) - static_cast<long>(moves_));
  return d;
}

}  // namespace rsc::rt
