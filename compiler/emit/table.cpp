#include "compiler/emit/table.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "compiler/world/world_impl.hpp"
#include "lang/text.hpp"

namespace rsc {

namespace {

rt::Ee to_rt(const EndEffector& ee) {
  switch (ee.kind) {
    case EndEffector::Kind::Home: return rt::Ee::home();
    case EndEffector::Kind::Else: return rt::Ee::elsewhere();
    case EndEffector::Kind::Location: return rt::Ee::at_location(static_cast<std::uint32_t>(ee.location));
    case EndEffector::Kind::At:
      return rt::Ee::at(static_cast<std::uint32_t>(ee.object), static_cast<std::uint32_t>(ee.grasp));
    case EndEffector::Kind::Hover:
      return rt::Ee::hover(static_cast<std::uint32_t>(ee.location), static_cast<std::uint32_t>(ee.grasp));
  }
  return rt::Ee::home();
}

rt::Action to_rt(const RobotAction& a) {
  auto u = [](int x) { return x < 0 ? 0u : static_cast<std::uint32_t>(x); };
  switch (a.kind) {
    case RobotAction::Kind::Transit: return rt::Action::transit(u(a.object), u(a.grasp));
    case RobotAction::Kind::Grab: return rt::Action::grab(u(a.object), u(a.grasp));
    case RobotAction::Kind::Transfer: return rt::Action::transfer(u(a.object), u(a.grasp), u(a.location));
    case RobotAction::Kind::Drop: return rt::Action::drop(u(a.object), u(a.grasp), u(a.location));
  }
  return {};
}

std::uint64_t file_fingerprint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return in.bad() ? 0 : rt::fingerprint(bytes);
}

rt::Frame frame(const Pose& p) { return {p.xyz, p.quat}; }

rt::PlaceGeom geom(const Pose& p, double tol, double angle_tol) {
  rt::PlaceGeom g;
  g.xyz = p.xyz;
  g.quat = p.quat;
  g.tolerance = tol;
  g.angle_tolerance = angle_tol;
  return g;
}

}  // namespace

rt::AbstractState to_runtime_state(const AbsState& s) {
  rt::AbstractState v;
  for (int loc : s.loc) v.loc.push_back(static_cast<std::uint32_t>(loc));
  v.ee = to_rt(s.ee);
  return v;
}

AbsState from_runtime_state(const rt::AbstractState& v) {
  AbsState a;
  for (std::uint32_t l : v.loc) a.loc.push_back(static_cast<int>(l));
  switch (v.ee.kind) {
    case rt::EeKind::Home: a.ee.kind = EndEffector::Kind::Home; break;
    case rt::EeKind::Else: a.ee.kind = EndEffector::Kind::Else; break;
    case rt::EeKind::Location:
      a.ee.kind = EndEffector::Kind::Location;
      a.ee.location = static_cast<int>(v.ee.location);
      break;
    case rt::EeKind::At:
      a.ee.kind = EndEffector::Kind::At;
      a.ee.object = static_cast<int>(v.ee.object);
      a.ee.grasp = static_cast<int>(v.ee.grasp);
      break;
    case rt::EeKind::Hover:
      a.ee.kind = EndEffector::Kind::Hover;
      a.ee.location = static_cast<int>(v.ee.location);
      a.ee.grasp = static_cast<int>(v.ee.grasp);
      break;
  }
  return a;
}

std::optional<rt::StrategyTable> make_strategy_table(
    const Scene& scene, const Costmap& costmap, const Dfa& dfa, const GameSolution& sol,
    const std::vector<std::pair<std::string, std::string>>& parameters, Diagnostics& diags, const World* world) {
  const Abstraction& abs = sol.abstraction();
  rt::StrategyTable t;
  t.scene = scene.name;
  t.budget = sol.budget;
  t.human_moves = static_cast<std::uint32_t>(sol.human_moves);
  t.algorithm = algorithm_name(scene.planner.algorithm);
  t.seed = scene.planner.seed;
  t.parameters = parameters;
  t.value = sol.value;
  t.winning = sol.winning;

  for (const Object& o : scene.objects) {
    t.objects.push_back(o.name);
    t.object_classes.push_back(o.classes);
  }
  for (const Location& l : scene.locations) t.locations.push_back(l.name);
  for (const Grasp& g : scene.grasps) t.grasps.push_back(g.name);
  t.atoms = dfa.atoms;

  for (const std::string& atom : dfa.atoms) {
    auto it = std::find_if(scene.propositions.begin(), scene.propositions.end(),
                           [&](const Proposition& p) { return p.atom == atom; });
    if (it == scene.propositions.end() || it->objects.empty()) {
      diags.error(scene.task.formula_loc, "the task's atom `" + atom + "` names no object of the scene",
                  "every at(X, L) / holding(X) must name an object or a class that some object has");
      return std::nullopt;
    }
    rt::Proposition p;
    p.kind = it->kind == Proposition::Kind::At ? rt::PropKind::At : rt::PropKind::Holding;
    for (int i : it->objects) p.objects.push_back(static_cast<std::uint32_t>(i));
    p.location = it->kind == Proposition::Kind::At ? static_cast<std::uint32_t>(it->location) : 0;
    t.propositions.push_back(std::move(p));
  }

  t.dfa.num_states = dfa.num_states;
  t.dfa.initial = dfa.initial;
  t.dfa.accepting = dfa.accepting;
  for (const DfaEdge& e : dfa.edges) {
    rt::DfaEdge re;
    re.src = e.src;
    re.dst = e.dst;
    for (const Cube& c : e.cubes) re.cubes.push_back({c.care, c.value});
    t.dfa.edges.push_back(std::move(re));
  }

  // Interchangeable objects (docs/semantics.md "Symmetry"): a game solved on canonical
  // states (GameSolution::reduced) has canonical rows; the table then carries the orbits
  // (section SYMM) and the real v0, and the runtime maps states and actions. Rows of a game
  // solved unreduced are written as they are, without orbits.
  const bool canonical_rows = sol.reduced();
  const StateId v0 = canonical_rows ? abs.initial() : sol.start_state;
  if (canonical_rows)
    for (int o : abs.orbit_of()) t.orbit_of.push_back(static_cast<std::uint32_t>(o));

  // Explicit states: v0 and every row's state, ordered by state code (rows are sorted by
  // (state, q, h), so row order is preserved).
  std::map<StateId, std::uint32_t> state_index;
  state_index[v0] = 0;
  for (const StrategyRow& r : sol.rows) state_index[r.state] = 0;
  std::uint32_t next = 0;
  for (auto& [id, idx] : state_index) {
    idx = next++;
    t.states.push_back(to_runtime_state(abs.decode(id)));
  }
  t.initial_state = state_index.at(v0);

  std::map<std::uint32_t, std::uint32_t> path_index;  // costmap path -> table path
  auto use_path = [&](std::uint32_t p) {
    auto [it, fresh] = path_index.try_emplace(p, static_cast<std::uint32_t>(t.paths.size()));
    if (fresh) {
      rt::WitnessPath wp;
      wp.waypoints = costmap.paths.at(p);
      t.paths.push_back(std::move(wp));
    }
    return it->second;
  };
  for (const StrategyRow& r : sol.rows) {
    rt::Row row;
    row.state = state_index.at(r.state);
    row.q = r.q;
    row.h = static_cast<std::uint32_t>(r.h);
    row.action = to_rt(r.action);
    row.cost = r.cost;
    row.value = r.value;
    std::vector<std::uint32_t> order;
    if (r.argmax >= 0 && static_cast<std::size_t>(r.argmax) < r.witnesses.size()) order.push_back(static_cast<std::uint32_t>(r.argmax));
    for (std::uint32_t w = 0; w < r.witnesses.size(); ++w)
      if (static_cast<int>(w) != r.argmax) order.push_back(w);
    for (std::uint32_t w : order) {
      std::uint32_t p = r.witnesses[w].path;
      if (p == WitnessPair::kNoPath || p >= costmap.paths.size()) continue;
      std::uint32_t idx = use_path(p);
      if (std::find(row.paths.begin(), row.paths.end(), idx) == row.paths.end()) row.paths.push_back(idx);
    }
    t.rows.push_back(std::move(row));
  }

  t.dof = costmap.dof;
  t.home = costmap.home;
  for (const Location& l : scene.locations) t.location_geom.push_back(geom(l.pose, l.tolerance, l.angle_tolerance));
  double else_tol = scene.else_region ? scene.else_region->min_separation / 2 : 0.05;
  for (const Pose& p : costmap.else_poses) t.else_samples.push_back(geom(p, else_tol, std::numeric_limits<double>::infinity()));
  for (std::uint32_t p = 0; p < costmap.num_positions; ++p)
    for (std::uint32_t g = 0; g < costmap.num_grasps; ++g) {
      const auto& cfg = costmap.pregrasp[p * costmap.num_grasps + g];
      if (!cfg) continue;
      rt::GraspConfig gc;
      gc.position = p;
      gc.grasp = g;
      gc.q = *cfg;
      t.grasp_configs.push_back(std::move(gc));
    }

  // Identity and execution (docs/rstrat.md "IDNT").
  t.scene_fingerprint = file_fingerprint(scene.path);
  t.robot_fingerprint = file_fingerprint(scene.robot.urdf);
  if (world && world->dof() == t.dof) {
    const auto& joints = world->impl().joints;
    for (std::uint32_t j = 0; j < t.dof; ++j) {
      rt::JointInfo ji;
      ji.name = j < scene.robot.joints.size() ? scene.robot.joints[j] : "joint_" + std::to_string(j);
      ji.lower = world->lower()[j];
      ji.upper = world->upper()[j];
      for (const auto& wj : joints)
        if (wj.planning == static_cast<int>(j)) ji.continuous = wj.type == JointInfo::Type::Continuous;
      t.joints.push_back(std::move(ji));
    }
  }
  for (const Grasp& g : scene.grasps) t.grasp_frames.push_back({frame(g.frame), g.approach, g.distance});
  for (const Object& o : scene.objects) t.object_shape_poses.push_back(frame(o.shape_pose));
  for (const Location& l : scene.locations) {
    std::vector<std::uint32_t> sb;
    for (int s : l.supported_by) sb.push_back(static_cast<std::uint32_t>(s));
    std::sort(sb.begin(), sb.end());
    sb.erase(std::unique(sb.begin(), sb.end()), sb.end());
    t.supported_by.push_back(std::move(sb));
  }

  // Where the robot is in the way of a human move (Abstraction::robot_place / in_the_way,
  // docs/semantics.md "Human moves"), so that the table's rules (rsc/rules.hpp) give the
  // game's human moves exactly.
  if (abs.has_robot_blocks()) {
    const auto L = static_cast<std::uint32_t>(scene.locations.size());
    const auto G = static_cast<std::uint32_t>(scene.grasps.size());
    auto add = [&](rt::RobotBlock b, std::size_t roadmap, std::uint32_t endpoint) {
      for (std::uint32_t l = 0; l < L; ++l) {
        b.target = l;
        b.objects = costmap.end_hit(roadmap, endpoint, l);
        if (b.objects != 0) t.robot_blocks.push_back(b);
      }
    };
    add(rt::RobotBlock{}, 0, Costmap::home_endpoint());
    for (std::uint32_t l = 0; l < L; ++l)
      for (std::uint32_t g = 0; g < G; ++g)
        add(rt::RobotBlock{rt::RobotBlock::Place::PreGrasp, l, g, 0, 0, 0}, 0, costmap.endpoint(l, g));
    for (std::uint32_t l = 0; l < L; ++l)
      for (std::uint32_t g = 0; g < G; ++g)
        for (std::uint32_t j = 0; j < scene.objects.size(); ++j) {
          const std::size_t hr = static_cast<std::size_t>(costmap.object_shape[j]) * G + g;
          const int r = hr < costmap.holding_roadmap.size() ? costmap.holding_roadmap[hr] : -1;
          if (r >= 0)
            add(rt::RobotBlock{rt::RobotBlock::Place::PrePlace, l, g, j, 0, 0}, static_cast<std::size_t>(r),
                costmap.endpoint(l, g));
        }
    std::sort(t.robot_blocks.begin(), t.robot_blocks.end());
  }

  auto [err, msg] = rt::validate_table(t);
  if (err != rt::LoadError::Ok) {
    diags.error({scene.path, 0, 0}, std::string("internal error: the strategy table fails the runtime's checks (") +
                                        rt::to_string(err) + "): " + msg);
    return std::nullopt;
  }
  return t;
}

}  // namespace rsc
