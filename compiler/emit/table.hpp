// Game solution -> runtime strategy table (runtime/include/rsc/strategy_table.hpp).
#pragma once

#include <optional>
#include <string>

#include "compiler/dfa/dfa.hpp"
#include "compiler/game/game.hpp"
#include "compiler/motion/costmap.hpp"
#include "compiler/world/world.hpp"
#include "lang/diag.hpp"
#include "lang/scene.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc {

/// An abstract state in the runtime's form (a row's state of the table), and back.
[[nodiscard]] rt::AbstractState to_runtime_state(const AbsState& s);
[[nodiscard]] AbsState from_runtime_state(const rt::AbstractState& v);

/// The runtime table of a solved game: names, propositions, the DFA, the explicit states of
/// every row (plus v0), the rows with their witness paths (argmax pair first), and the
/// geometry the runtime's γ needs. `parameters` are echoed into the table's header.
/// With `world`, also the robot's joints (names, limits, continuous flags); the scene and
/// robot fingerprints are those of the files `scene.path` and `scene.robot.urdf` (0 if
/// unreadable). Returns nullopt with an error if the result does not pass the runtime's
/// own validation.
std::optional<rt::StrategyTable> make_strategy_table(
    const Scene& scene, const Costmap& costmap, const Dfa& dfa, const GameSolution& sol,
    const std::vector<std::pair<std::string, std::string>>& parameters, Diagnostics& diags,
    const World* world = nullptr);

}  // namespace rsc
