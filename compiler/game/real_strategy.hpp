// The strategy at real states (docs/semantics.md "Symmetry"). A game solved on canonical
// states knows its choices and values at canonical states only; the tools that play it on
// real objects (the viewer, the nominal play, the explanations, the simulator's human) ask
// here: the state is canonicalised, and the choice is mapped back to the real objects, so
// that boxes keep their physical identity along a play. For a game solved unreduced, the
// plain lookups.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "compiler/game/abstraction.hpp"
#include "compiler/game/game.hpp"

namespace rsc {

class RealStrategy {
 public:
  /// `sol` (and its Abstraction) must outlive this object.
  explicit RealStrategy(const GameSolution& sol);
  /// Whether `sol` was solved on canonical states (GameSolution::reduced).
  [[nodiscard]] bool reduced() const { return reduced_; }
  [[nodiscard]] const GameSolution& solution() const { return *sol_; }
  /// The strategy's choice at real state s: state, action, next state and witnesses for the
  /// real objects (next = the real successor of s by the action). nullopt as GameSolution::choice.
  [[nodiscard]] std::optional<StrategyRow> choice(StateId s, std::uint32_t q, int h) const;
  [[nodiscard]] double robot_value(StateId s, std::uint32_t q, int h) const;
  [[nodiscard]] double human_value(StateId s, std::uint32_t q, int h) const;
  /// The state the solution is keyed by: canonical(s) when reduced, else s.
  [[nodiscard]] StateId key(StateId s) const { return reduced_ ? sol_->abstraction().canonical(s) : s; }

 private:
  const GameSolution* sol_;
  bool reduced_ = false;
  mutable std::vector<int> perm_;
  mutable std::vector<RobotEdge> edges_;
};

}  // namespace rsc
