// The abstraction IR G = (V, v0, As, Ae, F, Pi, rho) of the paper (Sec. IV-A/B, Algorithm 1),
// with the action costs F bound to a costmap by GetCost (Sec. IV-C, Algorithms 2 and 3).
// Semantics exactly as docs/semantics.md "Abstract states", "Robot actions", "Human actions",
// "Labels", "Costmap conditions".
//
// Compact representation: a state is a 64-bit mixed-radix code (StateId); successors are
// computed on demand, nothing is stored per state. Encoding (documented in docs/game.md):
//   loc value of object i:  0..m-1 = location l, m = ELSE, m+1+g = HAND(g)   (radix m+1+G)
//   ee value:               0 = HOME, 1 = ELSE (holding), 2+l = location l (holding),
//                           2+m+i*G+g = AT(i,g), 2+m+n*G+p*G+g = HOVER(p,g) with p = 0..m
//                           (p = m: an Else sample)                  (radix 2+m+n*G+(m+1)*G)
//   code = ee + Ree * (loc_0 + Rloc * (loc_1 + Rloc * (... loc_{n-1})))
// with m = |L|, G = number of scene grasps, n = number of objects.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/dfa/dfa.hpp"
#include "compiler/motion/costmap.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"

namespace rsc {

/// A state of the abstraction, as its mixed-radix code (see the file comment).
using StateId = std::uint64_t;

/// Where the end-effector is (docs/semantics.md "Abstract states").
struct EndEffector {
  enum class Kind : std::uint8_t {
    Home,      ///< hand empty, home configuration
    Else,      ///< holding: where it picked its object up from Else (an Else sample's pre-place)
    Location,  ///< holding: pre-image of PLACE at `location`
    At,        ///< hand empty: pre-image of grasp `grasp` for object `object`
    Hover,     ///< hand empty: the pre-grasp of `grasp` at `location` (0..m-1, or m = an Else
               ///< sample), where a human moved the object it was aligned with away
  };
  Kind kind = Kind::Home;
  int object = -1;    ///< At
  int grasp = -1;     ///< At, Hover
  int location = -1;  ///< Location; Hover: 0..m-1 or m (Else)
  friend bool operator==(const EndEffector&, const EndEffector&) = default;
};

/// The decoded form of a state. loc[i]: 0..m-1 = location, Abstraction::else_value() = ELSE,
/// Abstraction::hand_value(g) = HAND(g).
struct AbsState {
  std::vector<int> loc;
  EndEffector ee;
  friend bool operator==(const AbsState&, const AbsState&) = default;
};

/// A robot action of As. Ordering (for deterministic tie-breaking) is the tuple
/// (kind, object, grasp, location) with kinds ordered Transit < Grab < Transfer < Drop.
struct RobotAction {
  enum class Kind : std::uint8_t { Transit, Grab, Transfer, Drop };
  Kind kind = Kind::Transit;
  int object = -1;    ///< transit: target object; grab/transfer/drop: the object concerned
  int grasp = -1;     ///< transit: target grasp; grab/transfer/drop: the grasp used
  int location = -1;  ///< transfer/drop: the location; -1 otherwise
  friend bool operator==(const RobotAction&, const RobotAction&) = default;
  friend bool operator<(const RobotAction& a, const RobotAction& b) {
    if (a.kind != b.kind) return a.kind < b.kind;
    if (a.object != b.object) return a.object < b.object;
    if (a.grasp != b.grasp) return a.grasp < b.grasp;
    return a.location < b.location;
  }
};

/// One (start configuration, goal configuration) pair a motion action's GetCost maxed over:
/// costmap endpoints (Costmap::endpoint numbering), the cost of the rule chosen for it
/// (the least-cost rule satisfied in the state) and that rule's witness path id
/// (index into Costmap::paths; kNoPath when start == goal, which costs 0 with no motion).
struct WitnessPair {
  static constexpr std::uint32_t kNoPath = 0xffffffffu;
  std::uint32_t start = 0;
  std::uint32_t goal = 0;
  double cost = 0;
  std::uint32_t path = kNoPath;
};

/// An enabled robot action from a state, with its finite cost F(v, a).
struct RobotEdge {
  RobotAction action;
  StateId to = 0;
  double cost = 0;
  /// Roadmap the motion uses (0 = free hand), -1 for grab/drop.
  int roadmap = -1;
  /// Filled only when witnesses are requested: every pair GetCost maxed over, in
  /// (start, goal) order; `argmax` indexes the pair that gave the cost (first maximum).
  std::vector<WitnessPair> witnesses;
  int argmax = -1;
  /// rho(to), the letter of the successor (same as Abstraction::label(to)).
  std::uint64_t label = 0;
};

/// A human move move(i, t) of Ae; target -1 = ELSE.
struct HumanEdge {
  int object = 0;
  int target = -1;
  StateId to = 0;
  std::uint64_t label = 0;  ///< rho(to)
};

/// The abstraction of a scene over a costmap, labelled over the atoms of a DFA.
/// Stores the three inputs by reference: they must outlive the Abstraction.
class Abstraction {
 public:
  /// Builds the abstraction (a compiler stage: docs/architecture.md "How a stage fails").
  /// Problems (too many objects for 64-bit codes, a DFA atom that is not a proposition of the
  /// scene, a costmap of the wrong size) give nullopt with an error (DiagCode::Input) in `diags`.
  [[nodiscard]] static std::optional<Abstraction> build(const Scene& scene, const Costmap& costmap, const Dfa& dfa,
                                                        Diagnostics& diags);
  /// Same, discarding diagnostics.
  [[nodiscard]] static std::optional<Abstraction> build(const Scene& scene, const Costmap& costmap, const Dfa& dfa);

  /// Whether construction succeeded: always true for an Abstraction that build() returned
  /// (and for its relaxed() copy).
  [[nodiscard]] bool ok() const { return ok_; }

  [[nodiscard]] int num_objects() const { return n_; }
  [[nodiscard]] int num_locations() const { return m_; }
  [[nodiscard]] int num_grasps() const { return g_; }
  [[nodiscard]] int else_value() const { return m_; }
  [[nodiscard]] int hand_value(int grasp) const { return m_ + 1 + grasp; }
  [[nodiscard]] bool is_hand(int loc) const { return loc > m_; }
  /// Radix of the end-effector digit of a state code (s % ee_radix() is the ee value).
  [[nodiscard]] std::uint64_t ee_radix() const { return ee_radix_; }
  /// The loc value of `object` in state s.
  [[nodiscard]] int loc_of(StateId s, int object) const {
    return static_cast<int>((s / loc_pow_[static_cast<std::size_t>(object)]) % loc_radix_);
  }
  /// The end-effector value after a human moves `object`, which stood at loc value
  /// `object_loc`, with the hand at ee value `ee`: HOVER(object_loc, g) if the hand was
  /// aligned with it (AT(object, g)), else unchanged (docs/semantics.md "Human actions").
  [[nodiscard]] std::uint32_t ee_after_move(std::uint32_t ee, int object, int object_loc) const {
    const int at = static_cast<int>(ee) - 2 - m_;
    if (at < 0 || at >= n_ * g_ || at / g_ != object) return ee;
    return static_cast<std::uint32_t>(2 + m_ + n_ * g_ + object_loc * g_ + at % g_);
  }
  [[nodiscard]] const Scene& scene() const { return *scene_; }
  [[nodiscard]] const Costmap& costmap() const { return *costmap_; }
  [[nodiscard]] const Dfa& dfa() const { return *dfa_; }

  /// v0: objects at their initial locations (ELSE when Object::initial = -1), hand empty,
  /// ee = HOME.
  [[nodiscard]] StateId initial() const;

  [[nodiscard]] AbsState decode(StateId s) const;
  [[nodiscard]] StateId encode(const AbsState& s) const;
  /// Validity (docs/semantics.md): no two objects at one location, at most one in the hand, ee
  /// consistent with the hand; and (extension, docs/architecture.md) every occupied
  /// location's `supported_by` locations are occupied. Actions whose successor would break
  /// the support rule are not enabled, for the robot and the human alike.
  [[nodiscard]] bool valid(const AbsState& s) const;
  /// Number of valid states (combinatorial count, saturating at UINT64_MAX).
  [[nodiscard]] std::uint64_t count_valid_states() const;

  /// The enabled robot actions from `s` with finite cost, in RobotAction order (replaces
  /// the contents of `out`). With `witnesses`, each edge carries its GetCost pairs.
  void robot_actions(StateId s, std::vector<RobotEdge>& out, bool witnesses = false) const;
  /// The human moves from `s`, ordered by (object, target) with ELSE (-1) first. With
  /// `robot_in_the_way` false, also the moves that in_the_way forbids (the game computes the
  /// moves once per object placement and filters them per end-effector value).
  void human_actions(StateId s, std::vector<HumanEdge>& out, bool robot_in_the_way = true) const;

  /// Where the robot is in a state, when the state says so: roadmap (-1 = not known: holding
  /// at ELSE, aligned with an object in Else or hovering at an Else sample) and endpoint of
  /// the configuration.
  struct RobotPlace {
    int roadmap = -1;
    std::uint32_t endpoint = 0;
  };
  [[nodiscard]] RobotPlace robot_place(StateId s) const;
  /// The robot at `place` overlaps `object` set down at `location`: the human cannot put it
  /// there (docs/semantics.md, "Human moves").
  [[nodiscard]] bool in_the_way(const RobotPlace& place, int object, int location) const;
  /// Some robot configuration overlaps some location's object (else in_the_way is never true).
  [[nodiscard]] bool has_robot_blocks() const { return has_robot_blocks_; }

  /// rho(v) as a letter over dfa().atoms (bit b = atoms[b] true).
  [[nodiscard]] std::uint64_t label(StateId s) const;
  /// The true atoms of rho(v), sorted.
  [[nodiscard]] std::vector<std::string> label_atoms(StateId s) const;
  /// What DFA atom `b` means (docs/semantics.md "Labels"): holding an object of `objects`
  /// (bit i = object i), or one of them standing at `location`; location -2 for an atom no
  /// proposition defines (never true).
  struct AtomInfo {
    bool holding = false;
    int location = -1;
    std::uint64_t objects = 0;
  };
  [[nodiscard]] AtomInfo atom_info(std::size_t b) const {
    const AtomDef& a = atoms_[b];
    return {a.holding, a.location, a.objects};
  }
  /// DFA atoms that no scene proposition defines (always false).
  [[nodiscard]] const std::vector<std::string>& unmatched_atoms() const { return unmatched_; }

  /// "w1:table_1 w2:else black:hand(top) | ee=support_1"
  [[nodiscard]] std::string state_name(StateId s) const;
  /// Loc value as in abstraction.json: "table_1", "else", "hand:top".
  [[nodiscard]] std::string loc_name(int loc) const;
  /// Ee as in abstraction.json: "home", "else", "at:w1:top", "table_1", "hover:table_1:top",
  /// "hover:else:top".
  [[nodiscard]] std::string ee_name(const EndEffector& ee) const;
  /// "transit(w1,top)", "grab", "transfer(support_1)", "drop".
  [[nodiscard]] std::string action_name(const RobotAction& a) const;
  /// "move(w1,else)".
  [[nodiscard]] std::string action_name(const HumanEdge& e) const;
  /// Longer readable forms: "grab w1 with top", "drop w1 at support_1", ...
  [[nodiscard]] std::string action_text(const RobotAction& a) const;
  [[nodiscard]] std::string action_text(const HumanEdge& e) const;

  /// Interchangeable objects (docs/semantics.md "Symmetry"): per object, the smallest object
  /// index of its orbit. Computed from the scene, the costmap and the DFA atoms when the
  /// abstraction is built, whatever set_symmetry says (an object alone in its orbit has its
  /// own index).
  [[nodiscard]] const std::vector<int>& orbit_of() const { return orbit_of_; }
  /// The orbits of two or more objects, each ascending, ordered by their smallest index.
  [[nodiscard]] std::vector<std::vector<int>> orbits() const;
  /// The reduction is on (set_symmetry) and some orbit has two or more objects.
  [[nodiscard]] bool symmetric() const { return symmetry_on_ && has_orbit_; }
  /// Turns the reduction on (the default) or off (canonical() is then the identity: the
  /// unreduced game).
  void set_symmetry(bool on) { symmetry_on_ = on; }
  /// The canonical form of s under the orbit permutations (docs/semantics.md "Symmetry"):
  /// within each orbit the objects, by ascending index, take the orbit's loc values sorted
  /// ascending, an object the hand is AT first among equal values; ee = AT(i, g) follows i.
  /// The identity when !symmetric(). Allocates nothing.
  [[nodiscard]] StateId canonical(StateId s) const;
  /// The same, with perm[i] = the canonical index of real object i (perm is resized to n).
  [[nodiscard]] StateId canonical(StateId s, std::vector<int>& perm) const;

  /// Whether grasp g applies to object i (Grasp::classes empty, or naming the object or
  /// one of its classes).
  [[nodiscard]] bool grasp_applies(int object, int grasp) const;

  /// A copy in which geometry never forbids an action: every rule's condition counts as met,
  /// end overlaps and primitive sweeps as clear, infeasible GRASP/PLACE primitives and pairs
  /// without any rule as possible at cost kRelaxedPenalty (explain_missing_motions).
  [[nodiscard]] Abstraction relaxed() const;
  static constexpr double kRelaxedPenalty = 1e6;

  friend std::string explain_missing_motions(const Abstraction& abs);

 private:
  struct AtomDef {
    bool holding = false;
    int location = -1;
    std::uint64_t objects = 0;  // bit mask
  };
  // Raw decoded form for the hot paths.
  struct Raw;
  void decode_raw(StateId s, Raw& r) const;
  [[nodiscard]] StateId encode_raw(const Raw& r) const;
  // rho of r with object `changed` (if >= 0) moved to loc value `new_loc`.
  [[nodiscard]] std::uint64_t label_raw(const Raw& r, int changed, int new_loc) const;
  // Code of s (decoded as r) with object obj (if >= 0) at new_loc and ee = new_ee.
  [[nodiscard]] StateId successor(StateId s, const Raw& r, int obj, int new_loc, int new_ee) const;
  // GetCost over roadmap r between two endpoint sets, acting on `object`, in state r.
  // `start_aligned` / `goal_aligned`: the object standing at an end that is an Else sample
  // (the object the hand is aligned with there), or -1.
  [[nodiscard]] double get_cost(int roadmap, const std::vector<std::uint32_t>& starts,
                                const std::vector<std::uint32_t>& goals, int object, const Raw& raw,
                                RobotEdge* edge, int start_aligned = -1, int goal_aligned = -1) const;
  // The robot of roadmap r at endpoint e and the object standing at e's position (occupant
  // of a location, `aligned` at an Else sample) do not overlap (Costmap::end_hits).
  [[nodiscard]] bool end_clear(int roadmap, std::uint32_t e, int aligned, const Raw& raw) const;
  // The GRASP/PLACE sweep of `object` at position p with grasp g is clear of every object
  // that can stand elsewhere in raw (Costmap::primitive_hits).
  [[nodiscard]] bool primitive_clear(int object, std::uint32_t p, int g, const Raw& raw) const;
  [[nodiscard]] bool rule_satisfied(const CostRule& rule, int object, const Raw& raw) const;
  // Whether every occupied location's `supported_by` locations are occupied after object
  // `object` moves to loc value `new_loc` (a location, ELSE or HAND) in `raw`.
  [[nodiscard]] bool supports_hold(const Raw& raw, int object, int new_loc) const;

  Abstraction(const Scene& scene, const Costmap& costmap, const Dfa& dfa, Diagnostics& diags);
  // Whether swapping objects i and j maps the abstraction to itself (docs/semantics.md "Symmetry").
  [[nodiscard]] bool interchangeable(int i, int j) const;
  void compute_orbits();
  // canonical() with perm (n entries) filled when non-null.
  [[nodiscard]] StateId canonical_impl(StateId s, int* perm) const;

  const Scene* scene_ = nullptr;
  const Costmap* costmap_ = nullptr;
  const Dfa* dfa_ = nullptr;
  bool ok_ = false;
  int n_ = 0, m_ = 0, g_ = 0, p_ = 0;
  std::uint64_t loc_radix_ = 0, ee_radix_ = 0;
  int hover_base_ = 0;                      // ee value of HOVER(0, 0)
  std::vector<std::uint64_t> loc_pow_;      // ee_radix * loc_radix^i
  std::vector<std::uint8_t> applies_;       // [i*G+g]
  bool has_supports_ = false;               // some location has `supported_by`
  bool has_robot_blocks_ = false;           // some Costmap::end_hits bit at a location
  bool relaxed_ = false;                    // relaxed()
  std::vector<AtomDef> atoms_;
  std::vector<std::string> unmatched_;
  std::vector<int> orbit_of_;               // per object: smallest index of its orbit
  std::vector<int> orbit_members_;          // members of the orbits of >= 2 objects, orbit by orbit, ascending
  std::vector<int> orbit_begin_;            // orbit o: [orbit_begin_[o], orbit_begin_[o+1]) of orbit_members_
  bool has_orbit_ = false;
  bool symmetry_on_ = true;
};

/// Orbits from the scene alone (docs/semantics.md "Symmetry"): objects of one shape placed
/// alike in their frames, with the same applicable grasps, that every proposition of the scene
/// covers both or neither. What `rsc check` can say before the cost map; per object, the
/// smallest index of its orbit. Abstraction::orbit_of refines it with the cost map and the
/// task's atoms.
[[nodiscard]] std::vector<int> scene_orbit_of(const Scene& scene);

/// One line per orbit of two or more objects, "interchangeable: b1 b2 b3 (class box)" (the
/// classes every member has, if any), each ending in a newline; empty when there is none.
[[nodiscard]] std::string describe_orbits(const Scene& scene, const std::vector<int>& orbit_of);

}  // namespace rsc
