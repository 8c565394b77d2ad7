// Python bindings of the rsc runtime (pybind11): load a .rstrat table, observe, decide,
// read motions and planning requests. docs/runtime.md "Python". Values are copied into
// Python objects; the executive itself is the C++ one.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "rsc/executive.hpp"

namespace py = pybind11;
using namespace rsc::rt;

namespace {

using TablePtr = std::shared_ptr<StrategyTable>;  // read-only from Python: no setters

const char* kind_name(ActionKind k) {
  switch (k) {
    case ActionKind::Transit: return "transit";
    case ActionKind::Grab: return "grab";
    case ActionKind::Transfer: return "transfer";
    case ActionKind::Drop: return "drop";
  }
  return "?";
}
const char* plan_name(PlanKind k) {
  switch (k) {
    case PlanKind::None: return "none";
    case PlanKind::Target: return "target";
    case PlanKind::Connect: return "connect";
  }
  return "?";
}
const char* ee_name(EeKind k) {
  switch (k) {
    case EeKind::Home: return "home";
    case EeKind::At: return "at";
    case EeKind::Else: return "else";
    case EeKind::Location: return "location";
    case EeKind::Hover: return "hover";
  }
  return "?";
}

TablePtr load(const std::string& path) {
  LoadResult r = load_table_file(path);
  if (!r.ok()) throw py::value_error(std::string(to_string(r.error)) + ": " + r.message);
  return std::make_shared<StrategyTable>(std::move(r.table));
}
TablePtr load_bytes(const py::bytes& b) {
  LoadResult r = load_table(std::string_view(b));
  if (!r.ok()) throw py::value_error(std::string(to_string(r.error)) + ": " + r.message);
  return std::make_shared<StrategyTable>(std::move(r.table));
}

py::list pose_list(const std::array<double, 3>& xyz, const std::array<double, 4>& q) {
  py::list l;
  for (double v : xyz) l.append(v);
  for (double v : q) l.append(v);
  return l;
}

ObjPose to_pose(const std::vector<double>& p) {
  if (p.size() != 7) throw py::value_error("an object pose is 7 numbers: x y z qx qy qz qw");
  ObjPose o;
  for (int k = 0; k < 3; ++k) o.xyz[static_cast<std::size_t>(k)] = p[static_cast<std::size_t>(k)];
  for (int k = 0; k < 4; ++k) o.quat[static_cast<std::size_t>(k)] = p[static_cast<std::size_t>(3 + k)];
  return o;
}

py::dict observe_dict(const Executive& ex, const ObserveResult& r) {
  py::dict d;
  d["ok"] = r.ok;
  d["error"] = r.error;
  d["robot_action_confirmed"] = r.robot_action_confirmed;
  d["unexplained"] = r.unexplained;
  d["human_moves"] = r.human_moves;
  d["state"] = state_name(ex.table(), ex.state());
  return d;
}

py::dict decision_dict(const Decision& d) {
  py::dict o;
  o["status"] = to_string(d.status);
  o["guaranteed"] = d.guaranteed;
  o["kind"] = d.row >= 0 ? kind_name(d.action.kind) : "";
  o["object"] = d.action.object;
  o["grasp"] = d.action.grasp;
  o["location"] = d.action.location;
  o["name"] = d.name;
  o["row"] = d.row;
  o["path"] = d.path;
  py::list motion;
  for (const auto& w : d.motion) motion.append(py::cast(w));
  o["motion"] = motion;
  o["cost"] = d.cost;
  o["value"] = d.value;
  o["human_moves"] = d.human_moves;
  o["q"] = d.q;
  o["reason"] = d.reason;
  o["confirmed"] = d.confirmed;
  o["new_human_moves"] = d.new_human_moves;
  o["guarantee_voided"] = d.guarantee_voided;
  o["progress"] = d.progress;
  o["elapsed"] = d.elapsed;
  o["tube_distance"] = d.tube_distance;
  py::dict plan;
  plan["kind"] = plan_name(d.plan.kind);
  plan["object"] = d.plan.object;
  plan["grasp"] = d.plan.grasp;
  plan["pose"] = pose_list(d.plan.pose.xyz, d.plan.pose.quat);
  plan["target"] = std::vector<double>(d.plan.target.begin(), d.plan.target.end());
  plan["start_gap"] = d.plan.start_gap;
  o["plan"] = plan;
  return o;
}

}  // namespace

PYBIND11_MODULE(rsc_runtime, m) {
  m.doc() = "rsc runtime: run a compiled .rstrat strategy table in a controller (docs/runtime.md)";
  m.attr("format_version") = kFormatVersion;
  m.attr("__version__") = runtime_version();
  m.def("version", [] { return std::string(runtime_version()); }, "The runtime's release (semver, CHANGELOG.md)");
  m.def("fingerprint", [](const py::bytes& b) { return fingerprint(std::string_view(b)); },
        "FNV-1a 64 of bytes (the table's scene/robot fingerprints are this of the .rscene/URDF files)");

  py::class_<StrategyTable, TablePtr>(m, "Table", "A loaded, validated strategy table")
      .def_static("load", &load, py::arg("path"), "Load and validate a .rstrat file (ValueError with the reason)")
      .def_static("from_bytes", &load_bytes, py::arg("data"))
      .def_property_readonly("scene", [](const StrategyTable& t) { return t.scene; })
      .def_property_readonly("value", [](const StrategyTable& t) { return t.value; })
      .def_property_readonly("budget", [](const StrategyTable& t) { return t.budget; })
      .def_property_readonly("winning", [](const StrategyTable& t) { return t.winning; })
      .def_property_readonly("human_moves", [](const StrategyTable& t) { return t.human_moves; })
      .def_property_readonly("objects", [](const StrategyTable& t) { return t.objects; })
      .def_property_readonly("locations", [](const StrategyTable& t) { return t.locations; })
      .def_property_readonly("grasps", [](const StrategyTable& t) { return t.grasps; })
      .def_property_readonly("num_rows", [](const StrategyTable& t) { return t.rows.size(); })
      .def_property_readonly("dof", [](const StrategyTable& t) { return t.dof; })
      .def_property_readonly("home", [](const StrategyTable& t) { return t.home; })
      .def_property_readonly("joint_tolerance", [](const StrategyTable& t) { return t.joint_tolerance; })
      .def_property_readonly("joint_names", [](const StrategyTable& t) {
        std::vector<std::string> n;
        for (const auto& j : t.joints) n.push_back(j.name);
        return n;
      })
      .def_property_readonly("scene_fingerprint", [](const StrategyTable& t) { return t.scene_fingerprint; })
      .def_property_readonly("robot_fingerprint", [](const StrategyTable& t) { return t.robot_fingerprint; })
      .def("location_pose", [](const StrategyTable& t, std::size_t l) {
        if (l >= t.location_geom.size()) throw py::index_error("location out of range");
        return pose_list(t.location_geom[l].xyz, t.location_geom[l].quat);
      })
      .def("location_tolerance", [](const StrategyTable& t, std::size_t l) {
        if (l >= t.location_geom.size()) throw py::index_error("location out of range");
        return t.location_geom[l].tolerance;
      })
      .def_property_readonly("num_else_samples", [](const StrategyTable& t) { return t.else_samples.size(); })
      .def("else_sample_pose", [](const StrategyTable& t, std::size_t s) {
        if (s >= t.else_samples.size()) throw py::index_error("Else sample out of range");
        return pose_list(t.else_samples[s].xyz, t.else_samples[s].quat);
      })
      .def("pregrasp", [](const StrategyTable& t, std::uint32_t position, std::uint32_t grasp,
                          std::uint32_t object) -> std::optional<std::vector<double>> {
        std::optional<std::vector<double>> any;
        for (const auto& c : t.grasp_configs) {
          if (c.position != position || c.grasp != grasp) continue;
          if (c.object == object) return c.q;
          if (c.object == kAnyObject) any = c.q;
        }
        return any;
      }, py::arg("position"), py::arg("grasp"), py::arg("object"),
         "Pre-grasp configuration of (position: location, or L + Else sample; grasp) for an object, or None")
      .def("path", [](const StrategyTable& t, std::size_t p) {
        if (p >= t.paths.size()) throw py::index_error("path out of range");
        return t.paths[p].waypoints;
      })
      .def("initial_locations", [](const StrategyTable& t) { return t.states[t.initial_state].loc; },
           "Location code per object in the initial state (0..L-1 location, L Else)")
      .def("object_index", [](const StrategyTable& t, const std::string& n) { return find_object(t, n); },
           py::arg("name"), "Index of the object named so, or -1")
      .def("location_index", [](const StrategyTable& t, const std::string& n) { return find_location(t, n); },
           py::arg("name"), "Index of the location named so, or -1")
      .def("grasp_index", [](const StrategyTable& t, const std::string& n) { return find_grasp(t, n); },
           py::arg("name"), "Index of the grasp named so, or -1")
      .def("describe", [](const StrategyTable& t) { return describe_table(t); });

  py::class_<Executive>(m, "Executive", "Runs a table: observe, next, action_done")
      .def(py::init([](TablePtr t, double position_hysteresis, double angle_hysteresis, double joint_hysteresis,
                       std::uint32_t max_repeats, double tube_radius, double stall_timeout, double action_timeout) {
             ExecutiveOptions o;
             o.position_hysteresis = position_hysteresis;
             o.angle_hysteresis = angle_hysteresis;
             o.joint_hysteresis = joint_hysteresis;
             o.max_repeats = max_repeats;
             o.tube_radius = tube_radius;
             o.stall_timeout = stall_timeout;
             o.action_timeout = action_timeout;
             try {
               return std::make_unique<Executive>(std::shared_ptr<const StrategyTable>(std::move(t)), o);
             } catch (const std::invalid_argument& e) {
               throw py::value_error(e.what());
             }
           }),
           py::arg("table"), py::arg("position_hysteresis") = ExecutiveOptions{}.position_hysteresis,
           py::arg("angle_hysteresis") = ExecutiveOptions{}.angle_hysteresis,
           py::arg("joint_hysteresis") = ExecutiveOptions{}.joint_hysteresis,
           py::arg("max_repeats") = ExecutiveOptions{}.max_repeats,
           py::arg("tube_radius") = ExecutiveOptions{}.tube_radius,
           py::arg("stall_timeout") = ExecutiveOptions{}.stall_timeout,
           py::arg("action_timeout") = ExecutiveOptions{}.action_timeout)
      .def("reset", &Executive::reset)
      .def("observe", [](Executive& ex, const std::vector<std::vector<double>>& poses, const std::vector<double>& joints,
                         int held_object, int held_grasp) {
             ContinuousObs o;
             for (const auto& p : poses) o.objects.push_back(to_pose(p));
             o.joints = joints;
             o.held_object = held_object;
             o.held_grasp = held_grasp;
             return observe_dict(ex, ex.observe_continuous(o));
           },
           py::arg("poses"), py::arg("joints"), py::arg("held_object") = -1, py::arg("held_grasp") = -1,
           "Continuous observation: a 7-number pose per object, the joints, the held object and grasp")
      .def("observe_symbolic", [](Executive& ex, const std::vector<int>& locs, const std::string& ee, std::uint32_t object,
                                  std::uint32_t grasp, std::uint32_t location) {
             Ee e;
             if (ee == "home") e = Ee::home();
             else if (ee == "at") e = Ee::at(object, grasp);
             else if (ee == "else") e = Ee::elsewhere();
             else if (ee == "location") e = Ee::at_location(location);
             else if (ee == "hover") e = Ee::hover(location, grasp);
             else throw py::value_error("ee is one of home, at, else, location, hover");
             return observe_dict(ex, ex.observe_symbolic(locs, e));
           },
           py::arg("locations"), py::arg("ee") = "home", py::arg("object") = 0, py::arg("grasp") = 0, py::arg("location") = 0)
      .def("next", [](Executive& ex) { return decision_dict(ex.next()); }, "The next decision, as a dict")
      .def("tick", [](Executive& ex, const std::vector<std::vector<double>>& poses, const std::vector<double>& joints,
                      double t, int held_object, int held_grasp) {
             ContinuousObs o;
             for (const auto& p : poses) o.objects.push_back(to_pose(p));
             o.joints = joints;
             o.held_object = held_object;
             o.held_grasp = held_grasp;
             return decision_dict(ex.tick(o, t));
           },
           py::arg("poses"), py::arg("joints"), py::arg("t"), py::arg("held_object") = -1, py::arg("held_grasp") = -1,
           "One control cycle (docs/runtime.md \"The tick model\"): the observation at time t (s), the decision")
      .def("set_planned_motion",
           [](Executive& ex, const std::vector<std::vector<double>>& path) { return ex.set_planned_motion(path); },
           py::arg("path"),
           "tick(): the motion executed for a NeedsPlanning action in progress (joints first, target last); "
           "judged like a witness from the next tick on. False if not accepted")
      .def_property_readonly("void_reason", [](const Executive& ex) { return ex.void_reason(); })
      .def_property_readonly("observed", &Executive::observed)
      .def("action_done", &Executive::action_done)
      .def_property_readonly("human_moves", &Executive::human_moves)
      .def_property_readonly("dfa_state", &Executive::dfa_state)
      .def_property_readonly("guarantee_lost", &Executive::guarantee_lost)
      .def_property_readonly("state", [](const Executive& ex) {
        py::dict d;
        d["locations"] = ex.state().loc;
        d["ee"] = ee_name(ex.state().ee.kind);
        d["object"] = ex.state().ee.object;
        d["grasp"] = ex.state().ee.grasp;
        d["location"] = ex.state().ee.location;
        d["name"] = state_name(ex.table(), ex.state());
        return d;
      })
      .def("joint_order", [](const Executive& ex, const std::vector<std::string>& names) {
        std::string why;
        auto o = ex.joint_order(names, &why);
        if (!o) throw py::value_error(why);
        return *o;
      });
}
