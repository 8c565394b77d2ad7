// Readable text of a strategy table: the `rsc show` header, action and state names.
#include <cmath>
#include <cstdio>
#include <string>

#include "rsc/strategy_table.hpp"

namespace rsc::rt {
namespace {

std::string num(double d) {
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", d);
  return buf;
}

std::string name_of(const std::vector<std::string>& v, std::uint32_t i, const char* kind) {
  if (i < v.size()) return v[i];
  return std::string(kind) + "#" + std::to_string(i);
}

}  // namespace

std::string action_name(const StrategyTable& t, const Action& a) {
  switch (a.kind) {
    case ActionKind::Transit:
      return "transit(" + name_of(t.objects, a.object, "object") + "," + name_of(t.grasps, a.grasp, "grasp") + ")";
    case ActionKind::Grab:
      return "grab(" + name_of(t.objects, a.object, "object") + "," + name_of(t.grasps, a.grasp, "grasp") + ")";
    case ActionKind::Transfer:
      return "transfer(" + name_of(t.locations, a.location, "location") + ")";
    case ActionKind::Drop:
      return "drop(" + name_of(t.locations, a.location, "location") + ")";
  }
  return "?";
}

std::string state_name(const StrategyTable& t, const AbstractState& v) {
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  std::string s = "(";
  for (std::size_t i = 0; i < v.loc.size(); ++i) {
    if (i) s += ", ";
    const std::uint32_t l = v.loc[i];
    if (l < L) s += t.locations[l];
    else if (l == L) s += "else";
    else s += "hand:" + name_of(t.grasps, l - L - 1, "grasp");
  }
  s += " | ee=";
  switch (v.ee.kind) {
    case EeKind::Home: s += "home"; break;
    case EeKind::At:
      s += "at:" + name_of(t.objects, v.ee.object, "object") + ":" + name_of(t.grasps, v.ee.grasp, "grasp");
      break;
    case EeKind::Else: s += "else"; break;
    case EeKind::Location: s += name_of(t.locations, v.ee.location, "location"); break;
    case EeKind::Hover:
      s += "hover:" + (v.ee.location == L ? std::string("else") : name_of(t.locations, v.ee.location, "location")) + ":" +
           name_of(t.grasps, v.ee.grasp, "grasp");
      break;
  }
  return s + ")";
}

std::string describe_table(const StrategyTable& t) {
  std::string s;
  auto line = [&](const std::string& k, const std::string& v) { s += k + ": " + v + "\n"; };
  line("format", "rstrat " + std::to_string(kFormatVersion));
  line("scene", t.scene);
  line("algorithm", t.algorithm);
  line("seed", std::to_string(t.seed));
  line("budget E", num(t.budget));
  line("human moves k", std::to_string(t.human_moves));
  for (const auto& [k, v] : t.parameters) line("param " + k, v);
  line("value E_p", num(t.value));
  line("winning", t.winning ? "yes" : "no");
  line("objects", std::to_string(t.objects.size()));
  // Orbits of interchangeable objects (section SYMM): the rows are canonical.
  for (std::uint32_t r = 0; r < t.orbit_of.size(); ++r) {
    if (t.orbit_of[r] != r) continue;
    std::string members;
    std::size_t count = 0;
    for (std::uint32_t i = r; i < t.orbit_of.size(); ++i)
      if (t.orbit_of[i] == r) members += (count++ ? " " : "") + name_of(t.objects, i, "object");
    if (count >= 2) line("interchangeable", members + " (rows in canonical form, docs/semantics.md \"Symmetry\")");
  }
  line("locations", std::to_string(t.locations.size()));
  line("grasps", std::to_string(t.grasps.size()));
  line("else samples", std::to_string(t.else_samples.size()));
  line("atoms", std::to_string(t.atoms.size()));
  std::size_t acc = 0, edges = t.dfa.edges.size();
  for (auto a : t.dfa.accepting) acc += a ? 1 : 0;
  line("dfa", std::to_string(t.dfa.num_states) + " states, " + std::to_string(acc) + " accepting, " +
                  std::to_string(edges) + " edges");
  line("abstract states", std::to_string(t.states.size()));
  line("rows", std::to_string(t.rows.size()));
  std::size_t wp = 0;
  for (const auto& p : t.paths) wp += p.waypoints.size();
  line("witness paths", std::to_string(t.paths.size()) + " (" + std::to_string(wp) + " waypoints)");
  line("robot blocks", std::to_string(t.robot_blocks.size()) + " (places where the robot is in the way of a human move)");
  line("dof", std::to_string(t.dof));
  line("grasp configurations", std::to_string(t.grasp_configs.size()));
  if (!t.joints.empty()) {
    std::string j;
    for (const JointInfo& ji : t.joints)
      j += (j.empty() ? "" : ", ") + ji.name + (ji.continuous ? " (continuous)" : " [" + num(ji.lower) + ", " + num(ji.upper) + "]");
    line("joints", j);
  }
  char fp[64];
  std::snprintf(fp, sizeof fp, "scene %016llx, robot %016llx", static_cast<unsigned long long>(t.scene_fingerprint),
                static_cast<unsigned long long>(t.robot_fingerprint));
  line("fingerprints", fp);
  return s;
}

namespace {
int index_of(const std::vector<std::string>& v, std::string_view name) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int find_object(const StrategyTable& t, std::string_view name) { return index_of(t.objects, name); }
int find_location(const StrategyTable& t, std::string_view name) { return index_of(t.locations, name); }
int find_grasp(const StrategyTable& t, std::string_view name) { return index_of(t.grasps, name); }

#ifndef RSC_RUNTIME_VERSION_STRING
#error "RSC_RUNTIME_VERSION_STRING is set by runtime/CMakeLists.txt"
#endif
const char* runtime_version() { return RSC_RUNTIME_VERSION_STRING; }

}  // namespace rsc::rt
