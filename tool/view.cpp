// rsc view: the viewer's data (rsc-view/1, docs/viewer.md) from the in-memory compile
// results, put into the bundled page template (viewer/). Everything the page shows comes
// from here: it never reads the .rstrat format.
#include "tool/view.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <tuple>

#include "compiler/dfa/dfa_emit.hpp"
#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/output.hpp"
#include "compiler/emit/render.hpp"
#include "compiler/game/game_emit.hpp"
#include "compiler/game/real_strategy.hpp"
#include "compiler/world/world.hpp"
#include "tool/common.hpp"
#include "tool/progress.hpp"

#ifndef RSC_VIEWER_TEMPLATE
#define RSC_VIEWER_TEMPLATE ""
#endif

namespace rsc::tool {

namespace {

using Json = nlohmann::ordered_json;

Json num_or_null(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

/// Rounded to 1e-6 (joint values, metres): enough for drawing, and keeps the page small.
double r6(double v) { return std::round(v * 1e6) / 1e6; }

Json pose_json(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.rotation());
  return Json{{"p", {r6(t.translation().x()), r6(t.translation().y()), r6(t.translation().z())}},
              {"q", {r6(q.x()), r6(q.y()), r6(q.z()), r6(q.w())}}};
}

Json pose_json(const Pose& p) {
  return Json{{"p", {r6(p.xyz[0]), r6(p.xyz[1]), r6(p.xyz[2])}},
              {"q", {r6(p.quat[0]), r6(p.quat[1]), r6(p.quat[2]), r6(p.quat[3])}}};
}

std::string base64(const std::string& in) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < in.size()) {
    unsigned v = static_cast<unsigned char>(in[i]) << 16;
    if (i + 1 < in.size()) v |= static_cast<unsigned char>(in[i + 1]) << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < in.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e.empty() ? e : e.substr(1);
}

/// Embedded meshes: file contents (base64) by a short key the page's loaders look up.
class MeshTable {
 public:
  /// Key of the file at `path` ("mesh0", ...); false with `error` set if unreadable.
  bool add(const std::string& path, std::string& key, std::string* error) {
    const auto it = keys_.find(path);
    if (it != keys_.end()) {
      key = it->second;
      return true;
    }
    std::string bytes;
    if (!read_file(path, bytes)) {
      if (error != nullptr) *error = "cannot read mesh `" + std::filesystem::path(path).filename().string() + "`";
      return false;
    }
    key = "mesh" + std::to_string(keys_.size());
    keys_.emplace(path, key);
    json_[key] = Json{{"ext", lower_ext(path)}, {"b64", base64(bytes)}};
    return true;
  }
  [[nodiscard]] const Json& json() const { return json_; }

 private:
  std::map<std::string, std::string> keys_;
  Json json_ = Json::object();
};

std::optional<Json> shape_json(const Shape& s, MeshTable& meshes, std::string* error) {
  Json j;
  switch (s.kind) {
    case Shape::Kind::Box: j = {{"kind", "box"}, {"size", {s.size[0], s.size[1], s.size[2]}}}; break;
    case Shape::Kind::Cylinder: j = {{"kind", "cylinder"}, {"radius", s.radius}, {"length", s.length}}; break;
    case Shape::Kind::Sphere: j = {{"kind", "sphere"}, {"radius", s.radius}}; break;
    case Shape::Kind::Capsule: j = {{"kind", "capsule"}, {"radius", s.radius}, {"length", s.length}}; break;
    case Shape::Kind::Mesh: {
      std::string key;
      if (!meshes.add(s.mesh, key, error)) return std::nullopt;
      j = {{"kind", "mesh"}, {"mesh", key}, {"scale", {s.scale[0], s.scale[1], s.scale[2]}}};
      break;
    }
  }
  return j;
}

/// "w1:table_1 w2:table_2 black:support_1 | hand home" (the spoiling plays' names, with
/// the end-effector said in words).
std::string state_words(const Abstraction& abs, StateId s) {
  std::string name = abs.state_name(s);
  const std::size_t bar = name.find(" | ee=");
  if (bar != std::string::npos) name.replace(bar, 6, " | hand ");
  return name;
}

struct NodeKey {
  StateId s;
  std::uint32_t q;
  int h;
  bool operator<(const NodeKey& o) const { return std::tie(s, q, h) < std::tie(o.s, o.q, o.h); }
};

/// Builds the rsc-view/1 document.
class ViewBuilder {
 public:
  ViewBuilder(const Compiled& c, std::size_t max_nodes)
      : c_(c), sc_(*c.scene), w_(*c.world), cm_(*c.costmap), sol_(*c.solution), abs_(sol_.abstraction()),
        real_(sol_), max_nodes_(max_nodes) {}

  /// When the play graph was cut (max_nodes): what was cut, in words; else empty.
  [[nodiscard]] const std::string& cut_note() const { return cut_note_; }
  /// When the automaton was not drawn (kMaxDfaPictureStates): why, in words; else empty.
  [[nodiscard]] const std::string& dfa_note() const { return dfa_note_; }

  std::optional<Json> build(std::string* error) {
    Json j;
    j["format"] = "rsc-view/1";
    j["name"] = sc_.name;
    j["value"] = num_or_null(sol_.value);
    j["value_text"] = format_value(sol_.value);
    j["budget"] = sol_.budget;
    j["human_moves"] = sol_.human_moves;
    j["winning"] = sol_.winning;
    j["reason"] = sol_.reason;
    j["formula"] = sc_.task.formula_text;
    auto robot = robot_json(error);
    if (!robot) return std::nullopt;
    j["robot"] = std::move(*robot);
    auto world = world_json(error);
    if (!world) return std::nullopt;
    j["world"] = std::move(*world);
    j["dfa"] = dfa_json();
    play_graph(j);
    j["costmap"] = costmap_json();
    j["meshes"] = meshes_.json();
    return j;
  }

 private:
  std::optional<Json> robot_json(std::string* error) {
    std::string urdf;
    if (!read_file(sc_.robot.urdf, urdf)) {
      if (error != nullptr) *error = "cannot read the URDF";
      return std::nullopt;
    }
    // Mesh references become keys of the embedded table, so the page loads nothing.
    const std::string urdf_dir = std::filesystem::path(sc_.robot.urdf).parent_path().string();
    static const std::regex kFilename(R"re(filename\s*=\s*("([^"]*)"|'([^']*)'))re");
    std::string rewritten;
    auto begin = std::sregex_iterator(urdf.begin(), urdf.end(), kFilename);
    std::size_t last = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
      const std::smatch& m = *it;
      const std::string file = m[2].matched ? m[2].str() : m[3].str();
      std::string key;
      if (!meshes_.add(resolve_urdf_mesh(file, urdf_dir), key, error)) return std::nullopt;
      rewritten.append(urdf, last, static_cast<std::size_t>(m.position(0)) - last);
      rewritten += "filename=\"" + key + "\"";
      last = static_cast<std::size_t>(m.position(0) + m.length(0));
    }
    rewritten.append(urdf, last, std::string::npos);
    Json r;
    r["urdf"] = rewritten;
    r["joints"] = sc_.robot.joints;
    r["home"] = sc_.robot.home;
    r["base"] = pose_json(sc_.robot.base);
    r["ee_link"] = sc_.robot.ee_link;
    r["tcp"] = pose_json(sc_.robot.tcp);
    return r;
  }

  std::optional<Json> world_json(std::string* error) {
    Json w;
    Json obstacles = Json::array();
    for (const Obstacle& o : sc_.world) {
      auto s = shape_json(o.shape, meshes_, error);
      if (!s) return std::nullopt;
      obstacles.push_back(Json{{"name", o.name}, {"shape", *s}, {"pose", pose_json(o.pose)}});
    }
    w["obstacles"] = obstacles;
    Json objects = Json::array();
    for (const Object& o : sc_.objects) {
      auto s = shape_json(o.shape, meshes_, error);
      if (!s) return std::nullopt;
      objects.push_back(Json{{"name", o.name}, {"classes", o.classes}, {"shape", *s}, {"shape_pose", pose_json(o.shape_pose)}});
    }
    w["objects"] = objects;
    Json positions = Json::array();
    for (std::uint32_t p = 0; p < w_.num_positions(); ++p) {
      const bool is_else = p >= w_.num_locations();
      Json pj{{"name", is_else ? "else " + std::to_string(p - w_.num_locations() + 1) : sc_.locations[p].name},
              {"else", is_else},
              {"pose", pose_json(w_.position_pose(p))}};
      Json pre = Json::array();
      for (std::uint32_t g = 0; g < w_.num_grasps(); ++g) {
        pre.push_back(w_.pregrasp(p, static_cast<int>(g)) ? pose_json(w_.pregrasp_tcp(p, static_cast<int>(g))) : Json(nullptr));
      }
      pj["pregrasp"] = pre;
      positions.push_back(pj);
    }
    w["positions"] = positions;
    Json grasps = Json::array();
    for (const Grasp& g : sc_.grasps) grasps.push_back(Json{{"name", g.name}, {"frame_inv", pose_json(to_iso(g.frame).inverse())}});
    w["grasps"] = grasps;
    if (sc_.else_region) {
      w["else"] = Json{{"pose", pose_json(sc_.else_region->pose)},
                       {"size", {sc_.else_region->size[0], sc_.else_region->size[1]}}};
    } else {
      w["else"] = nullptr;
    }
    return w;
  }

  // Above kMaxDfaPictureStates the picture is a note (an SVG of one line) and the guards are
  // the automaton's cubes as text (guard_to_string), not their minimal forms: both grow much
  // faster than the automaton (docs/viewer.md).
  Json dfa_json() {
    const Dfa& d = *c_.dfa;
    const bool picture = d.num_states <= kMaxDfaPictureStates;
    Json j;
    j["atoms"] = d.atoms;
    j["initial"] = d.initial;
    j["states"] = d.num_states;
    Json acc = Json::array();
    for (std::uint32_t q = 0; q < d.num_states; ++q) acc.push_back(d.accepting[q] != 0);
    j["accepting"] = acc;
    j["sink"] = d.sink();
    Json edges = Json::array();
    for (const DfaEdge& e : d.edges) {
      edges.push_back(Json{{"src", e.src}, {"dst", e.dst},
                           {"guard", picture ? readable_guard(e.cubes, d.atoms) : guard_to_string(e.cubes, d.atoms)}});
    }
    j["edges"] = edges;
    if (!picture) {
      dfa_note_ = "the task automaton has " + std::to_string(d.num_states) + " states, more than the " +
                  std::to_string(kMaxDfaPictureStates) + " drawn: its panel lists the edges with unminimised guards";
      j["svg"] = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"420\" height=\"40\"><text x=\"4\" y=\"24\" "
                 "font-family=\"Helvetica\" font-size=\"12\">not drawn: " + std::to_string(d.num_states) +
                 " states (more than " + std::to_string(kMaxDfaPictureStates) + ")</text></svg>";
      return j;
    }
    std::string err;
    auto svg = render_svg(dfa_to_dot(d, sc_.name + " task"), &err);
    j["svg"] = svg ? *svg : std::string();
    return j;
  }

  // Position of every object in state s: its location, an Else sample (object i prefers
  // sample i mod S, the next free one if taken), or -1 in the hand.
  std::vector<int> positions_of(const AbsState& a) const {
    const int m = abs_.num_locations();
    const int samples = static_cast<int>(w_.num_positions()) - m;
    std::vector<int> pos(a.loc.size(), -1);
    std::vector<char> taken(static_cast<std::size_t>(std::max(samples, 0)), 0);
    for (std::size_t i = 0; i < a.loc.size(); ++i) {
      const int v = a.loc[i];
      if (v < m) pos[i] = v;
      else if (v == abs_.else_value() && samples > 0) {
        int k = static_cast<int>(i) % samples;
        for (int t = 0; t < samples && taken[static_cast<std::size_t>(k)] != 0; ++t) k = (k + 1) % samples;
        taken[static_cast<std::size_t>(k)] = 1;
        pos[i] = m + k;
      }
    }
    return pos;
  }

  int state_index(StateId s) {
    const auto it = state_ids_.find(s);
    if (it != state_ids_.end()) return it->second;
    const int idx = static_cast<int>(states_.size());
    state_ids_.emplace(s, idx);
    const AbsState a = abs_.decode(s);
    Json st;
    st["id"] = std::to_string(s);  // a string: codes may exceed a JavaScript number's 53 bits
    st["name"] = state_words(abs_, s);
    st["pos"] = positions_of(a);
    int held = -1, grasp = -1;
    for (std::size_t i = 0; i < a.loc.size(); ++i) {
      if (abs_.is_hand(a.loc[i])) {
        held = static_cast<int>(i);
        grasp = a.loc[i] - abs_.num_locations() - 1;
      }
    }
    st["held"] = held;
    st["grasp"] = grasp;
    st["ee"] = abs_.ee_name(a.ee);
    st["ep"] = endpoint_of(a);
    states_.push_back(std::move(st));
    decoded_.push_back(a);
    return idx;
  }

  // The endpoint the hand is at in state a, when it is known (-1: not known from the state).
  std::int64_t endpoint_of(const AbsState& a) const {
    const std::vector<int> pos = positions_of(a);
    switch (a.ee.kind) {
      case EndEffector::Kind::Home: return Costmap::home_endpoint();
      case EndEffector::Kind::Else: return -1;
      case EndEffector::Kind::Hover:  // at an Else sample: the one it was at, which the state does not name
        return a.ee.location < abs_.num_locations()
                   ? static_cast<std::int64_t>(cm_.endpoint(static_cast<std::uint32_t>(a.ee.location), static_cast<std::uint32_t>(a.ee.grasp)))
                   : -1;
      case EndEffector::Kind::At: {
        const int p = pos[static_cast<std::size_t>(a.ee.object)];
        return p < 0 ? -1 : cm_.endpoint(static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(a.ee.grasp));
      }
      case EndEffector::Kind::Location: {
        for (std::size_t i = 0; i < a.loc.size(); ++i) {
          if (abs_.is_hand(a.loc[i])) {
            const int g = a.loc[i] - abs_.num_locations() - 1;
            return cm_.endpoint(static_cast<std::uint32_t>(a.ee.location), static_cast<std::uint32_t>(g));
          }
        }
        return -1;
      }
    }
    return -1;
  }

  const Config& endpoint_config(std::uint32_t e) const {
    if (e == Costmap::home_endpoint() || e > cm_.pregrasp.size() || !cm_.pregrasp[e - 1]) return cm_.home;
    return *cm_.pregrasp[e - 1];
  }

  static double dist(const Config& a, const Config& b) {
    double d = 0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    return d;
  }

  int add_path(const std::string& key, const std::vector<Config>& path) {
    const auto it = path_ids_.find(key);
    if (it != path_ids_.end()) return it->second;
    const int idx = static_cast<int>(paths_.size());
    path_ids_.emplace(key, idx);
    Json p = Json::array();
    for (const Config& q : path) {
      Json row = Json::array();
      for (double v : q) row.push_back(r6(v));
      p.push_back(row);
    }
    paths_.push_back(std::move(p));
    return idx;
  }

  // The motion the page animates for a robot step: [path, reversed] of the witness pair
  // that matches where the hand is and where it goes (else the pair that gave the cost);
  // for grab/drop the GRASP/PLACE approach at the object's position.
  Json motion(const StrategyRow& row, const AbsState& before, const AbsState& after) {
    if (row.action.kind == RobotAction::Kind::Grab || row.action.kind == RobotAction::Kind::Drop) {
      const std::vector<int> pos = positions_of(row.action.kind == RobotAction::Kind::Grab ? before : after);
      const int p = pos[static_cast<std::size_t>(row.action.object)];
      if (p < 0) return nullptr;
      const auto& ap = w_.approach_path(row.action.object, static_cast<std::uint32_t>(p), row.action.grasp);
      if (ap.empty()) return nullptr;
      return Json{{"path", add_path("a" + std::to_string(row.action.object) + ":" + std::to_string(p) + ":" +
                                        std::to_string(row.action.grasp),
                                    ap)},
                  {"rev", false},
                  {"approach", true}};
    }
    if (row.witnesses.empty()) return nullptr;
    const std::int64_t es = endpoint_of(before), eg = endpoint_of(after);
    int best = -1, best_score = -1;
    for (std::size_t i = 0; i < row.witnesses.size(); ++i) {
      const WitnessPair& wp = row.witnesses[i];
      const int score = (es >= 0 && wp.start == es ? 2 : 0) + (eg >= 0 && wp.goal == eg ? 1 : 0);
      if (score > best_score || (score == best_score && static_cast<int>(i) == row.argmax)) {
        best = static_cast<int>(i);
        best_score = score;
      }
    }
    const WitnessPair& wp = row.witnesses[static_cast<std::size_t>(best)];
    if (wp.path == WitnessPair::kNoPath || wp.path >= cm_.paths.size()) return nullptr;
    const std::vector<Config>& path = cm_.paths[wp.path];
    if (path.empty()) return nullptr;
    const Config& start = endpoint_config(wp.start);
    const bool rev = dist(path.back(), start) < dist(path.front(), start);
    return Json{{"path", add_path("w" + std::to_string(wp.path), path)}, {"rev", rev}, {"approach", false}};
  }

  int action_index(const RobotAction& a) {
    const std::string name = abs_.action_name(a);
    const auto it = action_ids_.find(name);
    if (it != action_ids_.end()) return it->second;
    const int idx = static_cast<int>(actions_.size());
    action_ids_.emplace(name, idx);
    const char* kind = "transit";
    switch (a.kind) {
      case RobotAction::Kind::Transit: kind = "transit"; break;
      case RobotAction::Kind::Grab: kind = "grab"; break;
      case RobotAction::Kind::Transfer: kind = "transfer"; break;
      case RobotAction::Kind::Drop: kind = "drop"; break;
    }
    actions_.push_back(Json{{"name", name}, {"text", abs_.action_text(a)}, {"kind", kind}, {"object", a.object},
                            {"grasp", a.grasp}, {"location", a.location}});
    return idx;
  }

  // The play graph: every HUMAN node (s, q, h) reachable from the start when the robot
  // follows the strategy and the human plays any allowed move or passes. A node holds its
  // values, the robot's answer if the human passes, and the node after each human move.
  // States are real: for a game solved on canonical states (docs/semantics.md "Symmetry")
  // RealStrategy maps every choice back to the real objects, so that a box keeps its
  // identity along a play.
  // Breadth-first; once max_nodes_ nodes exist the nodes still to expand keep their values
  // but not their successors ("cut": true), and the document says so ("truncated").
  void play_graph(Json& j) {
    std::map<NodeKey, int> ids;
    std::deque<NodeKey> queue;
    std::vector<NodeKey> keys;
    auto get = [&](const NodeKey& k) {
      const auto it = ids.find(k);
      if (it != ids.end()) return it->second;
      const int i = static_cast<int>(keys.size());
      ids.emplace(k, i);
      keys.push_back(k);
      queue.push_back(k);
      return i;
    };
    get({real_.reduced() ? abs_.initial() : sol_.start_state, sol_.start_q, sol_.human_moves});
    std::vector<Json> nodes;
    std::vector<HumanEdge> hedges;
    std::size_t cut = 0;
    while (!queue.empty()) {
      const NodeKey k = queue.front();
      queue.pop_front();
      const int si = state_index(k.s);
      Json n;
      n["s"] = si;
      n["q"] = k.q;
      n["h"] = k.h;
      n["hv"] = num_or_null(real_.human_value(k.s, k.q, k.h));
      n["rv"] = num_or_null(real_.robot_value(k.s, k.q, k.h));
      const bool acc = sol_.accepting(k.q);
      n["acc"] = acc;
      if (!acc && keys.size() >= max_nodes_) {
        n["cut"] = true;
        ++cut;
      } else if (!acc) {
        if (const std::optional<StrategyRow> row = real_.choice(k.s, k.q, k.h)) {
          n["a"] = action_index(row->action);
          n["c"] = row->cost;
          n["n"] = get({row->next, row->next_q, k.h});
          const int ni = state_index(row->next);
          n["mo"] = motion(*row, decoded_[static_cast<std::size_t>(si)], decoded_[static_cast<std::size_t>(ni)]);
        }
        if (k.h > 0) {
          abs_.human_actions(k.s, hedges);
          Json moves = Json::array();
          for (const HumanEdge& e : hedges) {
            const int t = get({e.to, sol_.step(k.q, e.to), k.h - 1});
            moves.push_back(Json{{"t", abs_.action_name(e)}, {"x", abs_.action_text(e)}, {"n", t}});
          }
          n["m"] = moves;
        }
      }
      nodes.push_back(std::move(n));
    }
    j["states"] = states_;
    j["actions"] = actions_;
    if (cut > 0) {
      cut_note_ = "the play graph is cut at " + std::to_string(max_nodes_) + " nodes (breadth-first from the start): " +
                  std::to_string(cut) + " of its " + std::to_string(nodes.size()) +
                  " nodes keep their values but not the robot's answer or the human's moves";
      j["truncated"] = Json{{"max_nodes", max_nodes_}, {"nodes", nodes.size()}, {"cut", cut}, {"text", cut_note_}};
    }
    j["nodes"] = nodes;
    j["paths"] = paths_;
    Json spoil = Json::array();
    for (const PlayStep& canonical_step : sol_.spoil) {
      const PlayStep st = real_step(canonical_step);
      const char* kind = "robot";
      switch (st.kind) {
        case PlayStep::Kind::HumanMove: kind = "human"; break;
        case PlayStep::Kind::Robot: kind = "robot"; break;
        case PlayStep::Kind::Blocked: kind = "blocked"; break;
        case PlayStep::Kind::Accepted: kind = "accepted"; break;
      }
      Json sj{{"kind", kind}, {"s", state_index(st.state)}, {"q", st.q}, {"h", st.h}, {"text", st.text},
              {"total", num_or_null(st.total)}};
      if (st.kind == PlayStep::Kind::HumanMove) sj["to"] = state_index(st.human.to);
      if (st.kind == PlayStep::Kind::Robot) {
        sj["a"] = action_index(st.robot);
        if (const std::optional<StrategyRow> row = real_.choice(st.state, st.q, st.h); row && row->action == st.robot) {
          const int ni = state_index(row->next);
          sj["to"] = ni;
          sj["mo"] = motion(*row, decoded_[static_cast<std::size_t>(sj["s"].get<int>())], decoded_[static_cast<std::size_t>(ni)]);
        }
      }
      spoil.push_back(std::move(sj));
    }
    j["states"] = states_;  // the spoiling play may add states
    j["actions"] = actions_;
    j["spoil"] = spoil;
  }

  // Least cost of each (roadmap, start endpoint, goal endpoint) rule list, and how many
  // rules it holds (more than one: conditional costs).
  Json costmap_json() const {
    Json j;
    Json configs = Json::array();
    for (std::uint32_t e = 0; e < cm_.endpoints(); ++e) {
      if (e != Costmap::home_endpoint() && !cm_.pregrasp[e - 1]) {
        configs.push_back(nullptr);
        continue;
      }
      Json q = Json::array();
      for (double v : endpoint_config(e)) q.push_back(r6(v));
      configs.push_back(q);
    }
    j["endpoint_configs"] = configs;
    Json names = Json::array();
    for (const RoadmapInfo& r : cm_.roadmaps) names.push_back(r.name);
    j["roadmaps"] = names;
    Json eps = Json::array();
    eps.push_back("home");
    for (std::uint32_t p = 0; p < cm_.num_positions; ++p) {
      for (std::uint32_t g = 0; g < cm_.num_grasps; ++g) {
        const std::string pn = p < cm_.num_locations ? sc_.locations[p].name : "else " + std::to_string(p - cm_.num_locations + 1);
        eps.push_back(pn + "/" + sc_.grasps[g].name);
      }
    }
    j["endpoints"] = eps;
    Json hold = Json::array();
    for (int v : cm_.holding_roadmap) hold.push_back(v);
    j["holding_roadmap"] = hold;
    j["object_shape"] = cm_.object_shape;
    Json cost = Json::array();
    const std::uint32_t E = cm_.endpoints();
    for (std::size_t r = 0; r < cm_.roadmaps.size(); ++r) {
      Json rows = Json::array();
      for (std::uint32_t a = 0; a < E; ++a) {
        Json row = Json::array();
        for (std::uint32_t b = 0; b < E; ++b) {
          const auto& rules = cm_.at(r, a, b);
          if (rules.empty()) {
            row.push_back(nullptr);
            continue;
          }
          double best = kInfinity;
          for (const CostRule& cr : rules) best = std::min(best, cr.cost);
          row.push_back(Json::array({std::round(best * 1000) / 1000, rules.size()}));
        }
        rows.push_back(row);
      }
      cost.push_back(rows);
    }
    j["cost"] = cost;
    return j;
  }

  const Compiled& c_;
  const Scene& sc_;
  const World& w_;
  const Costmap& cm_;
  const GameSolution& sol_;
  // The spoiling play of a game solved on canonical states names canonical objects: each
  // step is replayed on the real state reached so far (real_state_), its object mapped back.
  PlayStep real_step(const PlayStep& st) {
    if (!real_.reduced()) return st;
    if (!spoil_started_) real_state_ = abs_.initial(), spoil_started_ = true;
    std::vector<int> perm;
    if (abs_.canonical(real_state_, perm) != st.state) real_state_ = st.state;  // lost track: show it as stored
    if (abs_.canonical(real_state_, perm) != st.state) return st;
    auto real_object = [&](int c) {
      const auto it = std::find(perm.begin(), perm.end(), c);
      return it == perm.end() ? c : static_cast<int>(it - perm.begin());
    };
    PlayStep out = st;
    out.state = real_state_;
    // The step's text names canonical objects and states: the real ones instead.
    auto rename = [&](const std::string& from, const std::string& to) {
      if (const std::size_t at = out.text.find(from); at != std::string::npos && from != to) out.text.replace(at, from.size(), to);
    };
    rename(abs_.state_name(st.state), abs_.state_name(real_state_));
    if (st.kind == PlayStep::Kind::HumanMove) {
      out.human.object = real_object(st.human.object);
      rename(abs_.action_name(st.human), abs_.action_name(HumanEdge{out.human.object, st.human.target, 0, 0}));
      rename(abs_.action_text(st.human), abs_.action_text(HumanEdge{out.human.object, st.human.target, 0, 0}));
      std::vector<HumanEdge> hedges;
      abs_.human_actions(real_state_, hedges);
      for (const HumanEdge& e : hedges)
        if (e.object == out.human.object && e.target == out.human.target) out.human = e;
      real_state_ = out.human.to;
    } else if (st.kind == PlayStep::Kind::Robot) {
      out.robot.object = real_object(st.robot.object);
      rename(abs_.action_name(st.robot), abs_.action_name(out.robot));
      std::vector<RobotEdge> edges;
      abs_.robot_actions(real_state_, edges);
      for (const RobotEdge& e : edges)
        if (e.action == out.robot) real_state_ = e.to;
    }
    return out;
  }
  StateId real_state_ = 0;
  bool spoil_started_ = false;
  const Abstraction& abs_;
  RealStrategy real_;
  MeshTable meshes_;
  std::map<StateId, int> state_ids_;
  Json states_ = Json::array();
  std::vector<AbsState> decoded_;
  std::map<std::string, int> action_ids_;
  Json actions_ = Json::array();
  std::map<std::string, int> path_ids_;
  Json paths_ = Json::array();
  std::size_t max_nodes_;
  std::string cut_note_;
  std::string dfa_note_;
};

std::string template_path() {
  if (const char* env = std::getenv("RSC_VIEWER_TEMPLATE"); env != nullptr && *env != '\0') return env;
  return RSC_VIEWER_TEMPLATE;
}

}  // namespace

bool check_runs(const Compiled& c, const std::string& path, const std::string& text, Diagnostics& diags) {
  const std::string fix = "record it with `rsc simulate SCENE -o DIR` of this scene (DIR/NAME.runs.json)";
  Json j;
  try {
    j = Json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Line and column of the byte the parser stopped at.
    int line = 1, col = 1;
    for (std::size_t k = 0; k + 1 < e.byte && k < text.size(); ++k) {
      if (text[k] == '\n') ++line, col = 1;
      else ++col;
    }
    std::string what = e.what();
    if (auto at = what.find("syntax error"); at != std::string::npos) what = what.substr(at);
    diags.error({path, line, col}, "the run record is not valid JSON: " + what, fix);
    return false;
  }
  const SrcLoc at{path, 1, 1};
  if (!j.is_object() || !j.contains("format") || j["format"] != "rsc-runs/1") {
    diags.error(at, "not a run record of `rsc simulate` (format rsc-runs/1)", fix);
    return false;
  }
  const Scene& sc = *c.scene;
  if (!j.contains("scene") || j["scene"] != sc.name) {
    const std::string other = !j.contains("scene")       ? "?"
                              : j["scene"].is_string() ? j["scene"].get<std::string>()
                                                       : j["scene"].dump();
    diags.error(at, "the run record is of scene `" + other + "`, not `" + sc.name + "`", fix);
    return false;
  }
  Json objs = Json::array();
  for (const Object& o : sc.objects) objs.push_back(o.name);
  if (!j.contains("objects") || j["objects"] != objs || !j.contains("joints") || j["joints"] != Json(sc.robot.joints) ||
      !j.contains("runs") || !j["runs"].is_array()) {
    diags.error(at, "the run record's objects or joints are not the scene's (or it has no runs)", fix);
    return false;
  }
  const double ep = j.contains("E_p") && j["E_p"].is_number() ? j["E_p"].get<double>() : INFINITY;
  const double v = c.solution ? c.solution->value : INFINITY;
  if (!(std::isinf(ep) && std::isinf(v)) && !(std::abs(ep - v) <= 1e-9 * std::max(1.0, std::abs(v))))
    diags.warning(at, "the runs were simulated with another strategy (E_p " + format_value(ep) + ", this one " +
                          format_value(v) + "); they replay as recorded",
                  "simulate again after compiling");
  return true;
}

std::string view_data_json(const Compiled& c, std::string* error, const std::string& runs_json, std::size_t max_nodes,
                           std::string* cut_note, std::string* dfa_note) {
  if (!c.scene || !c.world || !c.costmap || !c.solution) {
    if (error != nullptr) *error = "the scene was not compiled up to the game";
    return {};
  }
  ViewBuilder b(c, max_nodes);
  std::optional<Json> j = b.build(error);
  if (!j) return {};
  if (cut_note != nullptr) *cut_note = b.cut_note();
  if (dfa_note != nullptr) *dfa_note = b.dfa_note();
  if (!runs_json.empty()) {
    try {
      (*j)["runs"] = Json::parse(runs_json);
    } catch (const nlohmann::json::parse_error& e) {
      if (error != nullptr) *error = std::string("the run record is not valid JSON: ") + e.what();
      return {};
    }
  }
  // '<' only occurs inside JSON strings, where \u003c means the same: the data can then sit
  // in a <script> element whatever the URDF or names contain.
  std::string text = j->dump();
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    if (ch == '<') out += "\\u003c";
    else out += ch;
  }
  return out;
}

std::optional<std::string> view_page(const std::string& data_json, const std::string& title, std::string* error) {
  const std::string path = template_path();
  std::string page;
  if (path.empty() || !read_file(path, page)) {
    if (error != nullptr) {
      *error = path.empty() ? "the viewer was not built: Node.js (node and npm) was not found when rsc was configured; "
                              "install them (scripts/setup.sh) and rebuild"
                            : "the viewer template `" + path + "` is missing; rebuild rsc (the `rsc_viewer` target)";
    }
    return std::nullopt;
  }
  static const std::string kData = "/*RSC_VIEW_DATA*/null";
  static const std::string kTitle = "RSC_VIEW_TITLE";
  const std::size_t d = page.find(kData);
  if (d == std::string::npos) {
    if (error != nullptr) *error = "the viewer template `" + path + "` has no data slot; rebuild rsc";
    return std::nullopt;
  }
  page.replace(d, kData.size(), data_json);
  const std::size_t t = page.find(kTitle);
  if (t != std::string::npos && t < d) {
    std::string safe;
    for (char ch : title) {
      if (ch == '<' || ch == '>' || ch == '&' || ch == '"') safe += '_';
      else safe += ch;
    }
    page.replace(t, kTitle.size(), safe);
  }
  return page;
}

void add_view_options(CLI::App& cmd, ViewArgs& a) {
  cmd.add_option("input", a.input, "A compile output directory (with --scene) or a .rscene scene")->required();
  cmd.add_option("--scene", a.scene, "The scene the directory was compiled from");
  cmd.add_option("-o,--output", a.out, "Directory of NAME.html (default: the input directory, or out/NAME)");
  cmd.add_option("--runs", a.runs,
                 "A run record of `rsc simulate` (NAME.runs.json) to replay in the page (default: OUT/sim/NAME.runs.json "
                 "when it exists)");
  add_override_options(cmd, a.overrides, " (as given to rsc compile)");
  cmd.add_option("--max-nodes", a.max_nodes,
                 "Play graph nodes the page holds (default " + std::to_string(kMaxViewNodes) +
                     "); beyond, nodes keep their values but not their moves")
      ->check(CLI::PositiveNumber);
  cmd.add_flag("-q,--quiet", a.quiet, "No progress");
}

int cmd_view(const ViewArgs& a) {
  namespace fs = std::filesystem;
  std::string scene_path = a.scene;
  std::string dir;
  const bool input_is_dir = fs::is_directory(a.input);
  if (input_is_dir) {
    dir = a.input;
    if (scene_path.empty()) {
      std::fprintf(stderr,
                   "rsc view: %s is a compile output directory; give the scene it was compiled from with --scene SCENE\n"
                   "  (or run `rsc view SCENE`, or `rsc compile SCENE --view`)\n",
                   a.input.c_str());
      return code(Exit::Usage);
    }
  } else {
    if (!a.scene.empty()) {
      std::fprintf(stderr, "rsc view: --scene is only for a directory input\n");
      return code(Exit::Usage);
    }
    scene_path = a.input;
  }
  // The page template first: without it nothing else is worth computing.
  std::string terr;
  if (!view_page("/*RSC_VIEW_DATA*/null", "", &terr)) {
    std::fprintf(stderr, "rsc view: %s\n", terr.c_str());
    return code(Exit::NoViewer);
  }

  CompileOptions o;
  a.overrides.apply(o);
  Progress progress(!a.quiet);
  o.progress = [&](std::string_view stage, std::size_t done, std::size_t total) { progress.update(stage, done, total); };
  Diagnostics diags;
  SourceMap sources;
  std::unique_ptr<Compiled> c = compile_in_memory(scene_path, o, diags, sources);
  progress.finish();
  if (!c->solution) {
    print_diags(diags, sources);
    // No strategy: the compile failed (a status of Ok here would be a bug).
    return code(c->status == CompileResult::Status::Ok ? Exit::Internal : exit_for(c->status));
  }
  const std::string stem = safe_stem(c->scene->name);
  if (input_is_dir) {
    // The page must show the strategy the directory holds: the same scene and options
    // give the same bytes (docs/architecture.md), so compare the strategy JSON.
    std::string on_disk;
    const std::string sj = (fs::path(dir) / (stem + ".strategy.json")).string();
    if (!read_file(sj, on_disk)) {
      std::fprintf(stderr, "rsc view: %s: cannot read the strategy; is %s the output of `rsc compile %s`?\n", sj.c_str(),
                   dir.c_str(), scene_path.c_str());
      return code(Exit::Input);
    }
    if (on_disk != strategy_to_json(*c->solution)) {
      std::fprintf(stderr,
                   "rsc view: %s differs from the strategy of %s compiled now\n"
                   "  hint: pass rsc view the options the directory was compiled with (--seed, --milestones, -k, -E, "
                   "--algorithm), or recompile it\n",
                   sj.c_str(), scene_path.c_str());
      return code(Exit::Input);
    }
  }
  const std::string out_dir = !a.out.empty() ? a.out : input_is_dir ? dir : "out/" + stem;
  // The run record: given, or the one `rsc simulate` writes by default next to the page.
  std::string runs_path = a.runs, runs_text;
  if (runs_path.empty()) {
    const fs::path auto_path = fs::path(out_dir) / "sim" / (stem + ".runs.json");
    if (fs::is_regular_file(auto_path)) runs_path = auto_path.string();
  }
  if (!runs_path.empty()) {
    if (!read_file(runs_path, runs_text)) {
      std::fprintf(stderr, "rsc view: %s: cannot read the run record\n", runs_path.c_str());
      return code(Exit::Input);
    }
    // (Not in the source map: a record is one long line, a caret under it helps nobody.)
    Diagnostics rd;
    const bool ok = check_runs(*c, runs_path, runs_text, rd);
    print_diags(rd, SourceMap{});
    if (!ok) return code(Exit::Input);
    if (!a.quiet) std::printf("  runs from %s\n", runs_path.c_str());
  }
  std::string err, cut_note, dfa_note;
  const std::string data = view_data_json(*c, &err, runs_text, a.max_nodes, &cut_note, &dfa_note);
  if (data.empty()) {
    std::fprintf(stderr, "rsc view: %s\n", err.c_str());
    return code(Exit::Input);
  }
  Diagnostics nd;
  if (!cut_note.empty())
    nd.note({stem + ".html", 0, 0}, cut_note + "; the page says so where a play reaches such a node",
            "`rsc view --max-nodes N` raises the limit (a node costs about 400 bytes of the page)");
  if (!dfa_note.empty())
    nd.note({stem + ".html", 0, 0}, dfa_note,
            "`rsc dfa --scene " + scene_path + " --format svg -o FILE` draws the automaton however large");
  print_diags(nd, SourceMap{});
  auto page = view_page(data, c->scene->name, &err);
  if (!page) {
    std::fprintf(stderr, "rsc view: %s\n", err.c_str());
    return code(Exit::NoViewer);
  }
  OutputSet set(out_dir);
  set.add(stem + ".html", std::move(*page));
  Diagnostics wd;
  if (!set.commit(wd)) {
    print_diags(wd, sources);
    return code(Exit::Output);
  }
  if (!a.quiet) {
    for (const std::string& p : set.paths()) std::printf("  wrote %s\n", p.c_str());
  }
  return c->solution->winning ? code(Exit::Ok) : code(Exit::NotWinning);
}

}  // namespace rsc::tool
