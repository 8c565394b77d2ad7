// The strategy at real states (compiler/game/real_strategy.hpp).
#include "compiler/game/real_strategy.hpp"

#include <algorithm>

namespace rsc {

RealStrategy::RealStrategy(const GameSolution& sol) : sol_(&sol) {
  reduced_ = sol.reduced();
}

std::optional<StrategyRow> RealStrategy::choice(StateId s, std::uint32_t q, int h) const {
  if (!reduced_) return sol_->choice(s, q, h);
  const Abstraction& abs = sol_->abstraction();
  const StateId c = abs.canonical(s, perm_);
  std::optional<StrategyRow> row = sol_->choice(c, q, h);
  if (!row) return row;
  // The row names canonical objects: perm_[real] = canonical, so real = the i with perm_[i] = object.
  const auto it = std::find(perm_.begin(), perm_.end(), row->action.object);
  if (it == perm_.end()) return std::nullopt;
  row->action.object = static_cast<int>(it - perm_.begin());
  row->state = s;
  // The solution's `next` is canonical too (even when s is): the real successor instead.
  abs.robot_actions(s, edges_);
  for (const RobotEdge& e : edges_)
    if (e.action == row->action) {
      row->next = e.to;
      return row;
    }
  return std::nullopt;  // cannot happen for an automorphism (tests/game/symmetry_test.cpp)
}

double RealStrategy::robot_value(StateId s, std::uint32_t q, int h) const { return sol_->robot_value(key(s), q, h); }

double RealStrategy::human_value(StateId s, std::uint32_t q, int h) const { return sol_->human_value(key(s), q, h); }

}  // namespace rsc
