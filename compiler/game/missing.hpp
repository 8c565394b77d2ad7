// Why a task is impossible even without human moves, in terms of geometry: the motions and
// primitives the cheapest plan would need and that the costmap does not provide.
#pragma once

#include <string>

#include "compiler/game/abstraction.hpp"

namespace rsc {

/// When no robot plan reaches an accepting DFA state from the initial state (E_p = inf at
/// k = 0), finds the cheapest plan of the *relaxed* abstraction — every motion rule's
/// condition taken as met, every end overlap and primitive sweep taken as clear, and a pair
/// with no rule at all given a large cost — and lists, for the first step of that plan that
/// the real abstraction does not allow, what is missing: for a motion, each (start, goal)
/// pair it needs with its roadmap, and either "no path in the roadmap at all", the
/// positions each rule needs empty and the objects standing there, or the object the robot
/// overlaps at an end; for a grab or drop, the object the primitive's sweep meets. Returns
/// "" when the relaxed abstraction cannot reach the task either (then the formula or the
/// abstract moves are the reason, not the motions). Deterministic.
[[nodiscard]] std::string explain_missing_motions(const Abstraction& abs);

}  // namespace rsc
