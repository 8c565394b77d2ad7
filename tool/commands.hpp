// Subcommands of `rsc` implemented in their own files (tool/explain.cpp, tool/simulate.cpp).
// Each returns the process exit code (docs/exit-codes.md).
#pragma once

#include <cstdint>
#include <string>

namespace CLI {
class App;
}

namespace rsc::tool {

struct ExplainArgs {
  std::string input;  ///< .rscene (recompiled in memory) or .rstrat
  int depth = 3;
  bool worst = false;     ///< only the worst-case human's choice at each human turn
  int human_depth = -1;   ///< human moves shown along a branch (-1: all)
  bool hide_noop = false; ///< leave out human moves that change nothing (Else to Else)
};
int cmd_explain(const ExplainArgs& args);

struct SimulateArgs {
  std::string input;        ///< .rscene (compiled in memory) or .rstrat (then --scene is needed)
  std::string scene;        ///< the scene of a .rstrat, for geometry and collision checking
  std::string human = "random";  ///< random | adversarial | scripted:FILE
  int runs = 100;
  int first_run = 1;
  std::uint64_t seed = 1;
  std::string out;          ///< directory for the SVG/PNG figures (default: out/NAME/sim)
  int threads = -1;
  int online_milestones = 0;  ///< milestones of the run-time roadmaps; 0 = min(planner.milestones, 1000)
  int record = 20;          ///< runs in NAME.runs.json (run 1 and violating runs); 0 = no file
  bool quiet = false;
  // tick mode (docs/simulate.md "Tick mode"); tick_rate 0 = the step mode
  double tick_rate = 0;
  double joint_speed = 2.0;       ///< rad/s
  double grab_duration = 0.5;     ///< s
  double noise_mm = 0;
  double joint_noise_mrad = 0;
  double time_limit = 600;        ///< s of simulated time
  bool human_at_rest = false;     ///< the human's turn at an action's first cycle, not mid-motion
};
void add_simulate_options(CLI::App& cmd, SimulateArgs& args);
int cmd_simulate(const SimulateArgs& args);

}  // namespace rsc::tool
