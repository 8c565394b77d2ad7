// `rsc view`: one self-contained HTML page per compiled scene (docs/viewer.md). The page is
// the bundled viewer (viewer/, three.js + urdf-loader) with the scene's data inlined: the
// robot's URDF and meshes, the world, the positions, the strategy's reachable play graph
// with values, the witness motions, the DFA and the cost map.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "tool/common.hpp"

namespace rsc {
struct Compiled;
class Diagnostics;
}

namespace rsc::tool {

/// Default of `rsc view --max-nodes`: play graph nodes a page holds (about 10 MB of page).
inline constexpr std::size_t kMaxViewNodes = 25'000;

struct ViewArgs {
  std::string input;  ///< a compile output directory (then --scene) or a .rscene
  std::string scene;  ///< the scene a directory was compiled from
  std::string out;    ///< output directory (default: the input directory, or out/NAME)
  /// A run record of `rsc simulate` (NAME.runs.json) to embed; empty: OUT/sim/NAME.runs.json
  /// when it exists.
  std::string runs;
  SceneOverrides overrides;  ///< as given to `rsc compile`
  std::size_t max_nodes = kMaxViewNodes;  ///< play graph nodes in the page (then cut, and said)
  bool quiet = false;
};
void add_view_options(CLI::App& cmd, ViewArgs& args);
int cmd_view(const ViewArgs& args);

/// The viewer's data (rsc-view/1 JSON) of a compiled scene; empty when the compile did not
/// reach the game. `error` receives a reason for a failure (unreadable mesh). `runs_json`,
/// when not empty, is a run record (rsc-runs/1, checked by check_runs) put in as `runs`.
/// The play graph holds at most about `max_nodes` nodes: the nodes breadth-first beyond keep
/// their values but not their successors ("cut"), the document gets a `truncated` member and
/// `cut_note` (if given) the same words; empty when nothing was cut. An automaton of more
/// than kMaxDfaPictureStates states is not drawn (a one-line SVG says so) and its guards are
/// its cubes as text; `dfa_note` (if given) says so.
std::string view_data_json(const Compiled& c, std::string* error, const std::string& runs_json = {},
                           std::size_t max_nodes = kMaxViewNodes, std::string* cut_note = nullptr,
                           std::string* dfa_note = nullptr);

/// Checks that `text` (file `path`) is a run record of the compiled scene `c`: JSON, format
/// rsc-runs/1, the scene's name, objects and joints. Problems go to `diags`, located in the
/// file; a record of another strategy (E_p differs) is a warning.
bool check_runs(const Compiled& c, const std::string& path, const std::string& text, Diagnostics& diags);

/// The page: the viewer template (bundle inlined) with `data_json` put in. nullopt and
/// `error` set when the template is missing (the viewer was not built).
std::optional<std::string> view_page(const std::string& data_json, const std::string& title, std::string* error);

}  // namespace rsc::tool
