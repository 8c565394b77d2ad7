// Loading and validating `.rscene` files (docs/rscene.md): YAML (yaml-cpp) -> Scene.
// Every problem becomes a Diagnostic with the place of the offending key or value; all of
// them are collected and sorted. The walk is driven by the schema, never by the input's
// shape, so aliases, cycles and deep nesting cannot make it recurse without bound; the raw
// text is pre-scanned for nesting depth (lang/yaml_depth.hpp) before yaml-cpp, which
// recurses once per level, sees it.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

#include "lang/scene.hpp"
#include "lang/scene_yaml.hpp"
#include "lang/text.hpp"
#include "lang/urdf_read.hpp"
#include "lang/yaml_depth.hpp"

namespace rsc {

namespace {

namespace fs = std::filesystem;
using namespace scene_yaml;  // NOLINT(google-build-using-namespace): the readers, in this file only

/// Name -> index of the first entry with that name, for linear-time reference checks.
std::unordered_map<std::string, int> index_of(const std::vector<std::string>& names) {
  std::unordered_map<std::string, int> m;
  m.reserve(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) m.emplace(names[i], static_cast<int>(i));
  return m;
}

/// A hint for yaml-cpp's terse parser messages.
std::string yaml_hint(const std::string& msg, std::string_view text, int line) {
  // Tabs in the indentation are the most common cause of confusing YAML errors.
  std::size_t pos = 0;
  for (int l = 1; l < line && pos != std::string_view::npos; ++l) {
    pos = text.find('\n', pos);
    if (pos != std::string_view::npos) ++pos;
  }
  if (line > 0 && pos < text.size() && text[pos] == '\t') return "YAML does not allow tabs in indentation; indent with spaces";
  if (line > 0 && pos < text.size()) {
    std::string_view l = text.substr(pos, text.find('\n', pos) - pos);
    if (l.find(": !") != std::string_view::npos || l.find("- !") != std::string_view::npos)
      return "in YAML a value starting with `!` is a tag: put the value (e.g. the formula) in double quotes";
  }
  if (msg == "end of sequence flow not found") return "this `[` is never closed with `]`";
  if (msg == "end of map flow not found") return "this `{` is never closed with `}`";
  if (msg == "illegal flow end") return "a closing `]` or `}` does not match the bracket it should close";
  if (msg == "illegal map value") return "a `key: value` cannot start here; check the indentation and quote values containing `: `";
  if (msg == "end of map not found" || msg == "end of sequence not found")
    return "check the indentation: entries of one map or list start in the same column";
  if (msg.find("unknown escape") != std::string::npos) return "in double quotes write a backslash as `\\\\`";
  return "the file must be valid YAML; see docs/rscene.md";
}

/// The schema walk: the scene's sections, their keys and the references between them, read
/// with the located readers of scene_yaml::Reader.
class Loader : public Reader {
 public:
  Loader(std::string_view text, std::string file, std::string base_dir, FormulaManager& fm, const LoadOptions& opts)
      : Reader(text, std::move(file), std::move(base_dir), opts), fm_(fm) {}

  std::optional<Scene> run();

 private:
  // ---- sections -----------------------------------------------------------------------------
  void robot(const Entry& e, Scene& s);
  void check_urdf(Scene& s, const SrcLoc& urdf_loc, const std::vector<SrcLoc>& joint_locs,
                  const std::vector<SrcLoc>& home_locs, const SrcLoc& ee_loc,
                  const std::vector<std::pair<SrcLoc, SrcLoc>>& collision_locs);
  void world(const Entry& e, Scene& s);
  void locations(const Entry& e, Scene& s);
  void objects(const Entry& e, Scene& s);
  void else_region(const Entry& e, Scene& s);
  void grasps(const Entry& e, Scene& s);
  void costs(const Entry& e, Scene& s);
  void task(const Entry& e, Scene& s);
  void planner(const Entry& e, Scene& s);
  SrcLoc formula_place(const YAML::Node& n, const std::string& value, std::vector<SrcLoc>& map_out) const;

  FormulaManager& fm_;
  /// Grasp `classes` entries, checked once objects are known.
  std::vector<std::pair<std::string, SrcLoc>> grasp_refs_;
  SrcLoc joint_weights_loc_;
  SrcLoc grasps_loc_;
};

// ---- robot ----------------------------------------------------------------------------------

void Loader::robot(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  s.robot.loc = kl;
  auto f = map(e.value, kl, "`robot`", {"urdf", "base", "ee_link", "tcp", "joints", "home", "allowed_collisions"},
               {"urdf", "ee_link", "joints", "home"});
  if (!f) return;
  bool ok = true;
  SrcLoc urdf_loc, ee_loc;
  std::vector<SrcLoc> joint_locs, home_locs;
  std::vector<std::pair<SrcLoc, SrcLoc>> coll_locs;
  bool urdf_ok = false;
  if (const Entry* u = f->find("urdf")) {
    urdf_loc = vloc(u->value, loc(u->key_node));
    if (auto p = file_path(u->value, loc(u->key_node), "`urdf`", "URDF", opts_.max_urdf_bytes,
                           "a URDF is a short XML file that references its meshes; check that this is the right file")) {
      s.robot.urdf = *p;
      urdf_ok = true;
    }
  }
  if (const Entry* b = f->find("base")) {
    if (auto p = pose(b->value, loc(b->key_node), "`base`")) s.robot.base = *p;
  }
  if (const Entry* t = f->find("tcp")) {
    if (auto p = pose(t->value, loc(t->key_node), "`tcp`")) s.robot.tcp = *p;
  }
  if (const Entry* l = f->find("ee_link")) {
    ee_loc = vloc(l->value, loc(l->key_node));
    if (auto v = string(l->value, loc(l->key_node), "`ee_link`")) s.robot.ee_link = *v;
    else ok = false;
  }
  if (const Entry* j = f->find("joints")) {
    if (auto items = list(j->value, loc(j->key_node), "`joints`")) {
      if (items->empty()) {
        error(vloc(j->value, loc(j->key_node)), "`joints` is empty", "list the robot's planning joints, base to tip");
        ok = false;
      }
      std::map<std::string, SrcLoc> seen;
      for (const YAML::Node& i : *items) {
        auto v = string(i, loc(j->key_node), "each entry of `joints`");
        if (!v) {
          ok = false;
          continue;
        }
        SrcLoc il = vloc(i, loc(j->key_node));
        if (auto prev = seen.find(*v); prev != seen.end()) {
          error(il, "joint " + quote(*v) + " is listed twice in `joints`");
          ok = false;
          continue;
        }
        seen.emplace(*v, il);
        s.robot.joints.push_back(*v);
        joint_locs.push_back(il);
      }
    } else {
      ok = false;
    }
  }
  if (const Entry* h = f->find("home")) {
    SrcLoc hl = loc(h->key_node);
    if (auto items = list(h->value, hl, "`home`")) {
      bool hok = true;
      for (const YAML::Node& i : *items) {
        auto v = number(i, hl, "each value of `home`", Sign::Any);
        if (v) {
          s.robot.home.push_back(*v);
          home_locs.push_back(vloc(i, hl));
        } else {
          hok = false;
        }
      }
      if (hok && ok && s.robot.home.size() != s.robot.joints.size()) {
        error(vloc(h->value, hl),
              "`home` has " + std::to_string(s.robot.home.size()) +
                  (s.robot.home.size() == 1 ? " value" : " values") + " but `joints` names " +
                  std::to_string(s.robot.joints.size()) + " joints",
              "give one value (rad, or m for a prismatic joint) per planning joint, in the same order");
        hok = false;
      }
      if (!hok) ok = false;
    } else {
      ok = false;
    }
  }
  if (const Entry* a = f->find("allowed_collisions")) {
    SrcLoc al = loc(a->key_node);
    if (auto items = list(a->value, al, "`allowed_collisions`")) {
      for (const YAML::Node& i : *items) {
        SrcLoc il = vloc(i, al);
        if (!i.IsSequence() || i.size() != 2 || !i[0].IsScalar() || !i[1].IsScalar()) {
          error(il, "each entry of `allowed_collisions` must be a pair of link names `[link_a, link_b]`, not " +
                        what_is(i));
          continue;
        }
        s.robot.allowed_collisions.emplace_back(i[0].Scalar(), i[1].Scalar());
        coll_locs.emplace_back(vloc(i[0], il), vloc(i[1], il));
      }
    }
  }
  if (urdf_ok && opts_.check_files) check_urdf(s, urdf_loc, joint_locs, home_locs, ee_loc, coll_locs);
}

void Loader::check_urdf(Scene& s, const SrcLoc& urdf_loc, const std::vector<SrcLoc>& joint_locs,
                        const std::vector<SrcLoc>& home_locs, const SrcLoc& ee_loc,
                        const std::vector<std::pair<SrcLoc, SrcLoc>>& collision_locs) {
  std::string urdf_error;
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_quietly(s.robot.urdf, urdf_error);
  if (!model) {
    std::string why = urdf_error.empty() ? "" : ": " + urdf_error;
    error(urdf_loc, "cannot load the URDF" + why, "check that the file is a valid URDF robot description");
    return;
  }
  std::vector<std::string> links, joints;
  for (const auto& [n, l] : model->links_) links.push_back(n);
  for (const auto& [n, j] : model->joints_) joints.push_back(n);  // std::map: sorted
  auto link = model->getLink(s.robot.ee_link);
  if (!s.robot.ee_link.empty() && !link) {
    std::string h = did_you_mean(s.robot.ee_link, links);
    error(ee_loc, "the URDF has no link " + quote(s.robot.ee_link),
          h.empty() ? "its links are " + backticked_list(links) : h);
  }
  // Joints that move the end-effector link, base to tip.
  std::vector<std::string> chain;
  for (auto l = link; l && l->parent_joint; l = l->getParent()) {
    chain.push_back(l->parent_joint->name);
    if (chain.size() > model->joints_.size()) break;  // malformed tree: stop
  }
  std::reverse(chain.begin(), chain.end());
  int last_index = -1;
  std::string last_name;
  for (std::size_t i = 0; i < s.robot.joints.size(); ++i) {
    const std::string& jn = s.robot.joints[i];
    const SrcLoc& jl = i < joint_locs.size() ? joint_locs[i] : s.robot.loc;
    auto j = model->getJoint(jn);
    if (!j) {
      std::string h = did_you_mean(jn, joints);
      error(jl, "the URDF has no joint " + quote(jn), h.empty() ? "its joints are " + backticked_list(joints) : h);
      continue;
    }
    if (j->type != urdf::Joint::REVOLUTE && j->type != urdf::Joint::CONTINUOUS && j->type != urdf::Joint::PRISMATIC) {
      error(jl, "joint " + quote(jn) + " is not movable (planning joints are revolute, continuous or prismatic)");
      continue;
    }
    if (link) {
      auto pos = std::find(chain.begin(), chain.end(), jn);
      if (pos == chain.end()) {
        error(jl, "joint " + quote(jn) + " does not move the end-effector link " + quote(s.robot.ee_link),
              "planning joints must lie on the chain from the URDF root to `ee_link`");
        continue;
      }
      int index = static_cast<int>(pos - chain.begin());
      if (index < last_index) {
        error(jl, "joint " + quote(jn) + " comes before " + quote(last_name) + " in the kinematic chain",
              "list the planning joints from base to tip");
      }
      last_index = index;
      last_name = jn;
    }
    if (i < s.robot.home.size() && s.robot.home.size() == s.robot.joints.size() &&
        j->type != urdf::Joint::CONTINUOUS && j->limits) {
      double v = s.robot.home[i];
      double lo = j->limits->lower, hi = j->limits->upper;
      constexpr double kSlack = 1e-9;
      if (lo <= hi && (v < lo - kSlack || v > hi + kSlack)) {
        error(i < home_locs.size() ? home_locs[i] : s.robot.loc,
              "home value " + num(v) + " of joint " + quote(jn) + " is outside its limits [" + num(lo) + ", " +
                  num(hi) + "]",
              "the URDF's <limit lower=... upper=...> of the joint bound it");
      }
    }
  }
  for (std::size_t i = 0; i < s.robot.allowed_collisions.size(); ++i) {
    const auto& [a, b] = s.robot.allowed_collisions[i];
    for (int side = 0; side < 2; ++side) {
      const std::string& ln = side == 0 ? a : b;
      if (model->getLink(ln)) continue;
      std::string h = did_you_mean(ln, links);
      error(side == 0 ? collision_locs[i].first : collision_locs[i].second, "the URDF has no link " + quote(ln),
            h.empty() ? "its links are " + backticked_list(links) : h);
    }
  }
}

// ---- world, locations, objects ----------------------------------------------------------------

void Loader::world(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  if (e.value.IsNull()) return;
  auto items = list(e.value, kl, "`world`");
  if (!items) return;
  // Over a limit the entries are still read (linear work, bounded by the file size) so
  // that references to them do not cause follow-on errors.
  list_within(*items, kl, "obstacles", limits::kMaxObstacles,
              "merge obstacles into fewer shapes (one mesh or a few boxes per fixture)");
  std::map<std::string, SrcLoc> seen;
  for (const YAML::Node& i : *items) {
    SrcLoc il = vloc(i, kl);
    auto f = map(i, il, entry_what(i, "obstacle"), {"name", "shape", "pose"}, {"name", "shape"});
    if (!f) continue;
    Obstacle o;
    o.loc = il;
    bool ok = true;
    if (const Entry* n = f->find("name")) {
      auto v = string(n->value, loc(n->key_node), "`name`");
      if (v) {
        if (!unique_name(*v, n->value, il, "obstacle", seen)) ok = false;
        o.name = *v;
      } else {
        ok = false;
      }
    }
    if (const Entry* sh = f->find("shape")) {
      if (auto v = shape(sh->value, loc(sh->key_node), "`shape`")) o.shape = *v;
      else ok = false;
    }
    if (const Entry* p = f->find("pose")) {
      if (auto v = pose(p->value, loc(p->key_node), "`pose`")) o.pose = *v;
      else ok = false;
    }
    if (ok && f->find("name") && f->find("shape")) s.world.push_back(std::move(o));
  }
}

void Loader::locations(const Entry& e, Scene& s) {
  struct SupportRef {
    std::size_t index;
    YAML::Node key, value;
    bool named;
  };
  std::vector<SupportRef> support_refs;
  SrcLoc kl = loc(e.key_node);
  auto items = list(e.value, kl, "`locations`");
  if (!items) return;
  const bool within = list_within(*items, kl, "locations", limits::kMaxLocations,
                                  "the abstraction has a state per placement of the objects on the locations; "
                                  "split the task into smaller scenes");
  std::map<std::string, SrcLoc> seen;
  for (const YAML::Node& i : *items) {
    SrcLoc il = vloc(i, kl);
    auto f = map(i, il, entry_what(i, "location"), {"name", "pose", "tolerance", "angle_tolerance", "supported_by"}, {"name", "pose"});
    if (!f) continue;
    Location l;
    l.loc = il;
    bool named = false;
    if (const Entry* n = f->find("name")) {
      if (auto v = name(n->value, loc(n->key_node), "location name")) {
        if (unique_name(*v, n->value, il, "location", seen)) {
          l.name = *v;
          named = true;
        }
      }
    }
    if (const Entry* p = f->find("pose")) {
      if (auto v = pose(p->value, loc(p->key_node), "`pose`")) l.pose = *v;
    }
    if (const Entry* t = f->find("tolerance")) {
      if (auto v = number(t->value, loc(t->key_node), "`tolerance`", Sign::Positive)) l.tolerance = *v;
    }
    if (const Entry* t = f->find("angle_tolerance")) {
      if (auto v = number(t->value, loc(t->key_node), "`angle_tolerance`", Sign::Positive)) l.angle_tolerance = *v;
    }
    if (const Entry* sb = f->find("supported_by")) support_refs.push_back({s.locations.size(), sb->key_node, sb->value, named});
    // Keep every named location (even with errors elsewhere) so references resolve.
    if (named) s.locations.push_back(std::move(l));
  }
  // `supported_by` names locations, possibly declared later: resolve after the list.
  std::vector<std::string> names;
  for (const Location& l : s.locations) names.push_back(l.name);
  const std::unordered_map<std::string, int> index = index_of(names);
  for (const SupportRef& r : support_refs) {
    if (!r.named) continue;
    Location& l = s.locations[r.index];
    SrcLoc sl = loc(r.key);
    auto items = list(r.value, sl, "`supported_by`");
    if (!items) continue;
    for (const YAML::Node& n : *items) {
      SrcLoc nl = vloc(n, sl);
      auto v = name(n, nl, "location name");
      if (!v) continue;
      auto it = index.find(*v);
      if (it == index.end()) {
        std::string h = did_you_mean(*v, names);
        error(nl, "unknown location " + quote(*v) + " in `supported_by`",
              h.empty() ? "the locations are " + backticked_list(names) : h);
        continue;
      }
      int idx = it->second;
      if (idx == static_cast<int>(r.index)) {
        error(nl, "location " + quote(l.name) + " cannot rest on itself", "list the locations below it");
        continue;
      }
      if (std::find(l.supported_by.begin(), l.supported_by.end(), idx) == l.supported_by.end()) l.supported_by.push_back(idx);
    }
    std::sort(l.supported_by.begin(), l.supported_by.end());
  }
  // No cycles: a location cannot (indirectly) rest on itself. (Quadratic: skipped when
  // the scene is already refused for having too many locations.)
  for (std::size_t start = 0; within && start < s.locations.size(); ++start) {
    std::vector<int> stack(s.locations[start].supported_by.begin(), s.locations[start].supported_by.end());
    std::vector<char> seen_loc(s.locations.size(), 0);
    bool cycle = false;
    while (!stack.empty() && !cycle) {
      int x = stack.back();
      stack.pop_back();
      if (x == static_cast<int>(start)) cycle = true;
      if (seen_loc[static_cast<std::size_t>(x)]) continue;
      seen_loc[static_cast<std::size_t>(x)] = 1;
      for (int y : s.locations[static_cast<std::size_t>(x)].supported_by) stack.push_back(y);
    }
    if (cycle)
      error(s.locations[start].loc, "location " + quote(s.locations[start].name) + " rests on itself through `supported_by`",
            "`supported_by` must not form a cycle");
  }
}

/// Default placement of a shape's centre in the object frame (bottom centre, z up).
Pose default_shape_pose(const Shape& sh) {
  Pose p;
  switch (sh.kind) {
    case Shape::Kind::Box: p.xyz[2] = sh.size[2] / 2; break;
    case Shape::Kind::Cylinder: p.xyz[2] = sh.length / 2; break;
    case Shape::Kind::Capsule: p.xyz[2] = sh.length / 2 + sh.radius; break;
    case Shape::Kind::Sphere: p.xyz[2] = sh.radius; break;
    case Shape::Kind::Mesh: break;
  }
  return p;
}

void Loader::objects(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  auto items = list(e.value, kl, "`objects`");
  if (!items) return;
  const bool within = list_within(*items, kl, "objects", limits::kMaxObjects,
                                  "the abstraction grows exponentially with the objects; split the task into "
                                  "smaller scenes");
  std::map<std::string, SrcLoc> seen;
  std::vector<std::string> location_names;
  for (const Location& l : s.locations) location_names.push_back(l.name);
  const std::unordered_map<std::string, int> location_index = index_of(location_names);
  std::map<int, std::string> occupied;  // location index -> object
  struct ClassRef {
    std::string object, cls;
    SrcLoc where;
  };
  std::vector<ClassRef> class_refs;
  for (const YAML::Node& i : *items) {
    SrcLoc il = vloc(i, kl);
    auto f = map(i, il, entry_what(i, "object"), {"name", "classes", "shape", "shape_pose", "at", "pose"}, {"name", "shape", "at"});
    if (!f) continue;
    Object o;
    o.loc = il;
    bool named = false;
    if (const Entry* n = f->find("name")) {
      if (auto v = name(n->value, loc(n->key_node), "object name")) {
        if (unique_name(*v, n->value, il, "object", seen)) {
          o.name = *v;
          named = true;
        }
      }
    }
    if (const Entry* c = f->find("classes")) {
      std::vector<SrcLoc> locs;
      o.classes = name_list(c->value, loc(c->key_node), "`classes`", &locs);
      for (std::size_t k = 0; k < o.classes.size(); ++k) class_refs.push_back({o.name, o.classes[k], locs[k]});
      std::sort(o.classes.begin(), o.classes.end());
      o.classes.erase(std::unique(o.classes.begin(), o.classes.end()), o.classes.end());
    }
    bool have_shape = false;
    if (const Entry* sh = f->find("shape")) {
      if (auto v = shape(sh->value, loc(sh->key_node), "`shape`")) {
        o.shape = *v;
        o.shape_pose = default_shape_pose(o.shape);
        have_shape = true;
      }
    }
    if (const Entry* sp = f->find("shape_pose")) {
      if (auto v = pose(sp->value, loc(sp->key_node), "`shape_pose`")) o.shape_pose = *v;
    }
    const Entry* pe = f->find("pose");
    if (const Entry* a = f->find("at")) {
      SrcLoc al = vloc(a->value, loc(a->key_node));
      if (auto v = string(a->value, loc(a->key_node), "`at`")) {
        if (*v == "else") {
          if (!pe) {
            error(al, "object " + quote(o.name) + " starts at `else` but has no `pose`",
                  "give the object's initial pose, e.g. `pose: {xyz: [0.3, -0.4, 0]}`");
          } else if (auto p = pose(pe->value, loc(pe->key_node), "`pose`")) {
            o.else_pose = *p;
          }
        } else {
          auto it = location_index.find(*v);
          if (it == location_index.end()) {
            std::string h = did_you_mean(*v, location_names);
            error(al, "unknown location " + quote(*v),
                  h.empty() ? (location_names.empty() ? "declare it under `locations`, or use `else`"
                                                      : "the locations are " + backticked_list(location_names) +
                                                            ", or `else`")
                            : h);
          } else {
            o.initial = it->second;
            if (auto occ = occupied.find(o.initial); occ != occupied.end()) {
              error(al, "objects " + quote(occ->second) + " and " + quote(o.name) + " both start at " + quote(*v),
                    "a location holds at most one object; start one of them elsewhere (another location or `else`)");
            } else {
              occupied.emplace(o.initial, o.name);
            }
          }
          if (pe) {
            error(loc(pe->key_node), "`pose` is only used with `at: else`",
                  "an object at a location stands at the location's pose; remove `pose`");
          }
        }
      }
    }
    // Keep every named object (even with errors elsewhere) so references resolve.
    (void)have_shape;
    if (named) s.objects.push_back(std::move(o));
  }
  // An object cannot start on a location whose supports are empty (`supported_by`).
  // (Quadratic: skipped when the scene is already refused for having too many objects.)
  for (const Object& o : s.objects) {
    if (o.initial < 0 || !within) continue;
    for (int sup : s.locations[static_cast<std::size_t>(o.initial)].supported_by) {
      bool held = std::any_of(s.objects.begin(), s.objects.end(), [&](const Object& x) { return x.initial == sup; });
      if (!held)
        error(o.loc, "object " + quote(o.name) + " starts at " + quote(s.locations[static_cast<std::size_t>(o.initial)].name) +
                         ", which rests on " + quote(s.locations[static_cast<std::size_t>(sup)].name) + ", but nothing starts there",
              "start an object at " + quote(s.locations[static_cast<std::size_t>(sup)].name) + " or move this one");
    }
  }
  // A class named like another object would make `at(X, L)` mean two things.
  for (const ClassRef& r : class_refs) {
    if (r.cls == r.object || !seen.count(r.cls)) continue;
    error(r.where, "class " + quote(r.cls) + " of object " + quote(r.object) + " is the name of another object",
          "`at(" + r.cls + ", ...)` would cover both; rename the class or the object");
  }
}

void Loader::else_region(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  auto f = map(e.value, kl, "`else`", {"pose", "size", "samples", "min_separation"}, {"pose", "size"});
  if (!f) return;
  ElseRegion r;
  r.loc = kl;
  if (const Entry* p = f->find("pose")) {
    if (auto v = pose(p->value, loc(p->key_node), "`pose`")) r.pose = *v;
  }
  if (const Entry* z = f->find("size")) {
    if (auto v = numbers(z->value, loc(z->key_node), "`size`", 2, Sign::Positive)) r.size = {(*v)[0], (*v)[1]};
  }
  if (const Entry* n = f->find("samples")) {
    if (auto v = bounded_count(*n, "`samples`", 1, limits::kMaxElseSamples,
                               "every Else sample is a position of the abstraction and a roadmap endpoint per "
                               "grasp; a handful (the default is 4) suffices"))
      r.samples = static_cast<int>(*v);
  }
  if (const Entry* m = f->find("min_separation")) {
    if (auto v = number(m->value, loc(m->key_node), "`min_separation`", Sign::NonNegative)) r.min_separation = *v;
  }
  s.else_region = r;
}

void Loader::grasps(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  grasps_loc_ = kl;
  auto items = list(e.value, kl, "`grasps`");
  if (!items) return;
  list_within(*items, kl, "grasps", limits::kMaxGrasps,
              "every grasp adds a roadmap per object shape and an endpoint at every position; keep the few "
              "grasps the task needs");
  std::map<std::string, SrcLoc> seen;
  for (const YAML::Node& i : *items) {
    SrcLoc il = vloc(i, kl);
    auto f = map(i, il, entry_what(i, "grasp"), {"name", "frame", "approach", "distance", "classes"}, {"name", "frame"});
    if (!f) continue;
    Grasp g;
    g.loc = il;
    bool named = false;
    if (const Entry* n = f->find("name")) {
      if (auto v = name(n->value, loc(n->key_node), "grasp name")) {
        if (unique_name(*v, n->value, il, "grasp", seen)) {
          g.name = *v;
          named = true;
        }
      }
    }
    if (const Entry* fr = f->find("frame")) {
      if (auto v = pose(fr->value, loc(fr->key_node), "`frame`")) g.frame = *v;
    }
    if (const Entry* a = f->find("approach")) {
      if (auto v = numbers(a->value, loc(a->key_node), "`approach`", 3, Sign::Any)) {
        double n = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2]);
        if (n < 1e-9) {
          error(vloc(a->value, loc(a->key_node)), "`approach` is the zero vector", "give a direction, e.g. [0, 0, 1]");
        } else {
          g.approach = {(*v)[0] / n, (*v)[1] / n, (*v)[2] / n};
        }
      }
    }
    if (const Entry* d = f->find("distance")) {
      if (auto v = number(d->value, loc(d->key_node), "`distance`", Sign::NonNegative)) g.distance = *v;
    }
    if (const Entry* c = f->find("classes")) {
      std::vector<SrcLoc> locs;
      g.classes = name_list(c->value, loc(c->key_node), "`classes`", &locs);
      for (std::size_t k = 0; k < g.classes.size(); ++k) grasp_refs_.emplace_back(g.classes[k], locs[k]);
      std::sort(g.classes.begin(), g.classes.end());
      g.classes.erase(std::unique(g.classes.begin(), g.classes.end()), g.classes.end());
    }
    if (named) s.grasps.push_back(std::move(g));
  }
}

void Loader::costs(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  s.costs.loc = kl;
  auto f = map(e.value, kl, "`costs`", {"grasp", "place", "per_radian", "metric", "joint_weights"}, {});
  if (!f) return;
  if (const Entry* x = f->find("grasp"))
    if (auto v = number(x->value, loc(x->key_node), "`grasp`", Sign::NonNegative)) s.costs.grasp = *v;
  if (const Entry* x = f->find("place"))
    if (auto v = number(x->value, loc(x->key_node), "`place`", Sign::NonNegative)) s.costs.place = *v;
  if (const Entry* x = f->find("per_radian"))
    if (auto v = number(x->value, loc(x->key_node), "`per_radian`", Sign::NonNegative)) s.costs.per_radian = *v;
  if (const Entry* x = f->find("metric")) {
    if (auto v = string(x->value, loc(x->key_node), "`metric`")) {
      if (*v == "l2") s.costs.metric = CostSpec::Metric::L2;
      else if (*v == "l1") s.costs.metric = CostSpec::Metric::L1;
      else if (*v == "max") s.costs.metric = CostSpec::Metric::Max;
      else {
        std::string h = did_you_mean(*v, {"l1", "l2", "max"});
        error(vloc(x->value, loc(x->key_node)), "unknown metric " + quote(*v),
              h.empty() ? "use `l2`, `l1` or `max`" : h);
      }
    }
  }
  if (const Entry* x = f->find("joint_weights")) {
    joint_weights_loc_ = vloc(x->value, loc(x->key_node));
    if (auto v = numbers(x->value, loc(x->key_node), "`joint_weights`", 0, Sign::NonNegative)) s.costs.joint_weights = *v;
  }
}

void Loader::planner(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  s.planner.loc = kl;
  auto f = map(e.value, kl, "`planner`",
               {"algorithm", "milestones", "neighbors", "seed", "resolution", "threads", "ik_timeout"}, {});
  if (!f) return;
  if (const Entry* x = f->find("algorithm")) {
    if (auto v = string(x->value, loc(x->key_node), "`algorithm`")) {
      if (*v == "recursive") s.planner.algorithm = PlannerSpec::Algorithm::Recursive;
      else if (*v == "start-goal") s.planner.algorithm = PlannerSpec::Algorithm::StartGoal;
      else {
        std::string h = did_you_mean(*v, {"recursive", "start-goal"});
        error(vloc(x->value, loc(x->key_node)), "unknown planner algorithm " + quote(*v),
              h.empty() ? "use `recursive` (Alg. 3) or `start-goal` (Alg. 2)" : h);
      }
    }
  }
  if (const Entry* x = f->find("milestones"))
    if (auto v = bounded_count(*x, "`milestones`", 1, limits::kMaxMilestones,
                               "every roadmap keeps this many configurations, each joined to its nearest "
                               "neighbours; 2000 (the default) to 20000 suffice for a 6-joint arm"))
      s.planner.milestones = static_cast<int>(*v);
  if (const Entry* x = f->find("neighbors"))
    if (auto v = bounded_count(*x, "`neighbors`", 1, limits::kMaxNeighbors,
                               "each milestone gets this many candidate edges; 10 to 30 is typical (the default "
                               "is 12)"))
      s.planner.neighbors = static_cast<int>(*v);
  if (const Entry* x = f->find("seed"))
    if (auto v = integer(x->value, loc(x->key_node), "`seed`", 0, std::numeric_limits<long long>::max()))
      s.planner.seed = static_cast<std::uint64_t>(*v);
  if (const Entry* x = f->find("resolution")) {
    if (auto v = number(x->value, loc(x->key_node), "`resolution`", Sign::Positive)) {
      if (*v < limits::kMinResolution)
        limit_error(vloc(x->value, loc(x->key_node)),
                    "`resolution` " + num(*v) + " rad is finer than the limit of " + num(limits::kMinResolution) +
                        " rad",
                    "edges are collision-checked every `resolution` rad (witnesses at a quarter of it), so the "
                    "work grows with 1 / resolution; the default is 0.01");
      else
        s.planner.resolution = *v;
    }
  }
  if (const Entry* x = f->find("threads"))
    if (auto v = bounded_count(*x, "`threads`", 0, limits::kMaxThreads, "use `threads: 0` for all cores"))
      s.planner.threads = static_cast<int>(*v);
  if (const Entry* x = f->find("ik_timeout")) {
    if (auto v = number(x->value, loc(x->key_node), "`ik_timeout`", Sign::Positive)) {
      if (*v > limits::kMaxIkTimeout)
        limit_error(vloc(x->value, loc(x->key_node)),
                    "`ik_timeout` is " + num(*v) + " s; the limit is " + num(limits::kMaxIkTimeout) + " s",
                    "one IK query takes milliseconds; the default is 1 s");
      else
        s.planner.ik_timeout = *v;
    }
  }
}

/// Maps every byte of a scalar's value to its place in the file. yaml-cpp gives the place
/// of the scalar's token (the quote or block indicator); the content is aligned with the
/// raw text character by character, so escapes, folding and block indentation are handled.
SrcLoc Loader::formula_place(const YAML::Node& n, const std::string& value, std::vector<SrcLoc>& map_out) const {
  YAML::Mark m = n.Mark();
  map_out.clear();
  if (m.is_null() || m.pos < 0 || static_cast<std::size_t>(m.pos) >= text_.size()) {
    SrcLoc l = loc(n);
    map_out.assign(value.size() + 1, l);
    return l;
  }
  std::size_t p = static_cast<std::size_t>(m.pos);
  char c0 = text_[p];
  if (c0 == '"' || c0 == '\'') {
    ++p;
  } else if (c0 == '|' || c0 == '>') {
    std::size_t nl = text_.find('\n', p);
    p = nl == std::string_view::npos ? text_.size() : nl + 1;
  }
  for (char c : value) {
    bool ws = c == ' ' || c == '\n' || c == '\t';
    if (ws) {
      map_out.push_back(loc_of_pos(std::min(p, text_.size())));
      if (p < text_.size() && text_[p] == c) {
        ++p;
      } else {
        while (p < text_.size() && (text_[p] == ' ' || text_[p] == '\n' || text_[p] == '\r' || text_[p] == '\t')) ++p;
      }
      continue;
    }
    // Skip indentation / escapes until the character appears (bounded look-ahead).
    std::size_t q = p;
    constexpr std::size_t kLook = 8;
    while (q < text_.size() && q < p + kLook && text_[q] != c) ++q;
    if (q < text_.size() && text_[q] == c) p = q;
    map_out.push_back(loc_of_pos(std::min(p, text_.size())));
    if (p < text_.size()) ++p;
  }
  map_out.push_back(loc_of_pos(std::min(p, text_.size())));  // one past the end
  return map_out.front();
}

void Loader::task(const Entry& e, Scene& s) {
  SrcLoc kl = loc(e.key_node);
  s.task.loc = kl;
  auto f = map(e.value, kl, "`task`", {"formula", "budget", "human_moves"}, {"formula", "budget"});
  if (!f) return;
  if (const Entry* x = f->find("budget")) {
    SrcLoc l = loc(x->key_node);
    if (auto v = number(x->value, l, "`budget`", Sign::Any)) {
      if (*v <= 0)
        error(vloc(x->value, l), "the budget E must be greater than 0, not " + what_is(x->value),
              "E bounds the total cost of the robot's actions; e.g. `budget: 400`");
      else
        s.task.budget = *v;
    }
  }
  if (const Entry* x = f->find("human_moves")) {
    SrcLoc l = loc(x->key_node);
    if (auto v = integer(x->value, l, "`human_moves`", std::numeric_limits<int>::min(), std::numeric_limits<int>::max())) {
      if (*v < 0)
        error(vloc(x->value, l), "the number of human moves k must not be negative, not " + what_is(x->value),
              "k = 0 means the human never interferes");
      else if (*v > limits::kMaxHumanMoves)
        limit_error(vloc(x->value, l),
                    "the number of human moves k is " + std::to_string(*v) + "; the limit is " +
                        std::to_string(limits::kMaxHumanMoves),
                    "the game has a copy of every state per remaining human move; a few moves are typical");
      else
        s.task.human_moves = static_cast<int>(*v);
    }
  }
  if (const Entry* x = f->find("formula")) {
    SrcLoc l = loc(x->key_node);
    auto text = string(x->value, l, "`formula`");
    if (!text) return;
    s.task.formula_text = *text;
    std::vector<SrcLoc> places;
    s.task.formula_loc = formula_place(x->value, *text, places);
    // A single-line scalar without escapes maps its bytes to consecutive columns: parse it
    // at its place in the file. Otherwise parse against a private origin and move every
    // place into the file through the character alignment.
    bool linear = true;
    for (std::size_t i = 0; i < places.size() && linear; ++i)
      linear = places[i].line == s.task.formula_loc.line &&
               places[i].col == s.task.formula_loc.col + static_cast<int>(i);
    const std::string inner = "\x01formula";
    Diagnostics fd;
    ParseResult r = parse_ltlf(*text, fm_, fd, linear ? s.task.formula_loc : SrcLoc{inner, 1, 1});
    std::vector<std::size_t> text_lines{0};
    for (std::size_t i = 0; i < text->size(); ++i)
      if ((*text)[i] == '\n') text_lines.push_back(i + 1);
    auto place_of_offset = [&](std::size_t off) {
      return places.empty() ? s.task.formula_loc : places[std::min(off, places.size() - 1)];
    };
    for (Diagnostic d : fd.items()) {
      if (d.loc.file == inner) {
        std::size_t line = d.loc.line > 0 ? static_cast<std::size_t>(d.loc.line) : 1;
        std::size_t off = text_lines[std::min(line, text_lines.size()) - 1] +
                          static_cast<std::size_t>(std::max(d.loc.col, 1) - 1);
        d.loc = place_of_offset(off);
      }
      if (d.severity == Severity::Error) d.message = "in the formula: " + d.message;
      diags.add(std::move(d));
    }
    if (r.formula.is_null()) {
      if (!fd.has_errors()) error(s.task.formula_loc, "the formula could not be parsed");
      return;
    }
    s.task.formula = r.formula;
    // Atoms: checked against the scene's names in sections(), after objects are known.
    std::vector<std::string> objects, classes_and_objects, locs;
    for (const Object& o : s.objects) objects.push_back(o.name);
    std::vector<std::string> cls = s.classes();
    classes_and_objects = objects;
    classes_and_objects.insert(classes_and_objects.end(), cls.begin(), cls.end());
    std::sort(classes_and_objects.begin(), classes_and_objects.end());
    classes_and_objects.erase(std::unique(classes_and_objects.begin(), classes_and_objects.end()),
                              classes_and_objects.end());
    for (const Location& lo : s.locations) locs.push_back(lo.name);
    std::map<std::string, AtomUse> first_use;
    bool atoms_ok = true;
    for (const AtomUse& u : r.atoms) {
      first_use.emplace(u.atom, u);
      SrcLoc at = place_of_offset(u.offset);
      auto arg_at = [&](std::size_t k) {
        return k < u.arg_offsets.size() ? place_of_offset(u.arg_offsets[k]) : at;
      };
      if (u.kind.empty()) {
        error(at, "in the formula: " + quote(u.atom) + " is not a proposition of the scene",
              "use at(NAME, LOCATION) or holding(NAME)");
        atoms_ok = false;
        continue;
      }
      std::size_t want = u.kind == "at" ? 2 : 1;
      if (u.args.size() != want) {
        error(at, "in the formula: `" + u.kind + "` takes " + std::to_string(want) + " argument" +
                      (want == 1 ? "" : "s") + ", not " + std::to_string(u.args.size()),
              "use at(NAME, LOCATION) or holding(NAME)");
        atoms_ok = false;
        continue;
      }
      const std::string& subject = u.args[0];
      if (!std::binary_search(classes_and_objects.begin(), classes_and_objects.end(), subject)) {
        std::string h = did_you_mean(subject, classes_and_objects);
        error(arg_at(0), "in the formula: unknown object or class " + quote(subject),
              h.empty() ? (classes_and_objects.empty() ? "the scene declares no objects"
                                                       : "objects and classes: " + backticked_list(classes_and_objects))
                        : h);
        atoms_ok = false;
      }
      if (u.kind == "at") {
        const std::string& where = u.args[1];
        if (where == "else") {
          error(arg_at(1), "in the formula: `else` is not a location of interest",
                "atoms name locations declared under `locations`");
          atoms_ok = false;
        } else if (std::find(locs.begin(), locs.end(), where) == locs.end()) {
          std::string h = did_you_mean(where, locs);
          error(arg_at(1), "in the formula: unknown location " + quote(where),
                h.empty() ? (locs.empty() ? "the scene declares no locations" : "the locations are " + backticked_list(locs))
                          : h);
          atoms_ok = false;
        }
      }
    }
    if (!atoms_ok) return;
    for (const std::string& a : atoms_of(r.formula)) {
      auto it = first_use.find(a);
      if (it == first_use.end()) continue;  // cannot happen: every atom of the formula was written
      const AtomUse& u = it->second;
      Proposition p;
      p.kind = u.kind == "at" ? Proposition::Kind::At : Proposition::Kind::Holding;
      p.subject = u.args[0];
      p.atom = a;
      for (std::size_t oi = 0; oi < s.objects.size(); ++oi) {
        const Object& o = s.objects[oi];
        if (o.name == p.subject || std::binary_search(o.classes.begin(), o.classes.end(), p.subject))
          p.objects.push_back(static_cast<int>(oi));
      }
      if (p.kind == Proposition::Kind::At) {
        auto li = std::find(locs.begin(), locs.end(), u.args[1]);
        p.location = static_cast<int>(li - locs.begin());
      }
      s.propositions.push_back(std::move(p));
    }
  }
}

// ---- top level --------------------------------------------------------------------------------

std::optional<Scene> Loader::run() {
  Scene s;
  s.dir = base_dir_;
  if (text_.size() > opts_.max_file_bytes) {
    error({file_, 0, 0},
          "the scene file is too large (" + std::to_string(text_.size()) + " bytes; the limit is " +
              std::to_string(opts_.max_file_bytes) + ")",
          "a scene is a short YAML file; check that this is the right file");
    return std::nullopt;
  }
  // yaml-cpp reads UTF-16 and UTF-32 too, detected from NUL bytes; the depth scan below
  // reads bytes. A scene is UTF-8 text, so any NUL byte is refused here (found by fuzzing:
  // "\0[" decoded as UTF-16 opens a sequence the byte scan cannot see).
  if (const std::size_t z = text_.find('\0'); z != std::string_view::npos) {
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < z; ++i)
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    error({file_, line, static_cast<int>(z - line_start) + 1}, "the scene file contains a NUL byte",
          "a scene is UTF-8 text (UTF-16 and UTF-32 files are not read); check that this is the right file");
    return std::nullopt;
  }
  const YamlDepth depth = scan_yaml_depth(text_, opts_.max_depth);
  if (depth.depth > opts_.max_depth) {
    error({file_, depth.line, depth.col},
          "the scene nests too deeply (the limit is " + std::to_string(opts_.max_depth) + " levels)",
          "a scene needs only a few levels of nesting; check the brackets and indentation");
    return std::nullopt;
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text_));
  } catch (const YAML::Exception& ex) {
    SrcLoc l{file_, 0, 0};
    if (!ex.mark.is_null()) l = {file_, ex.mark.line + 1, ex.mark.column + 1};
    error(l, "YAML syntax error: " + ex.msg, yaml_hint(ex.msg, text_, l.line));
    return std::nullopt;
  } catch (const std::exception& ex) {
    error({file_, 0, 0}, std::string("cannot read the scene as YAML: ") + ex.what());
    return std::nullopt;
  }
  const SrcLoc top{file_, 1, 1};
  if (root.IsNull() || !root.IsDefined()) {
    error({file_, 0, 0}, "the scene file is empty",
          "a scene is a YAML map starting with `rscene: 1`; see docs/rscene.md");
    return std::nullopt;
  }
  if (!root.IsMap()) {
    error(vloc(root, top), "the scene must be a YAML map of sections, not " + what_is(root),
          "a scene starts with `rscene: 1` followed by `robot:`, `objects:`, `locations:`, `grasps:` and `task:`");
    return std::nullopt;
  }
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar() || it->first.Scalar() != "rscene") continue;
    const YAML::Node v = it->second;
    if (!v.IsScalar() || v.Scalar() != "1") {
      error(vloc(v, loc(it->first)), "unsupported schema version " + what_is(v), "this rsc reads `rscene: 1`");
      return std::nullopt;
    }
  }
  static const std::vector<std::string> sections = {"rscene", "name",   "robot",  "world", "objects", "locations",
                                                    "else",   "grasps", "costs", "task",  "planner"};
  auto f = map(root, SrcLoc{file_, 0, 0}, "the scene", sections, {"rscene", "robot", "objects", "locations", "grasps", "task"},
               "a scene has the sections `rscene: 1`, `robot`, `objects`, `locations`, `grasps` and `task`; see docs/rscene.md");
  if (!f) return std::nullopt;
  fs::path p(file_);
  s.name = p.stem().string();
  if (const Entry* n = f->find("name")) {
    if (auto v = string(n->value, loc(n->key_node), "`name`")) {
      bool ok = !v->empty() && std::all_of(v->begin(), v->end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }) && (*v)[0] != '.';
      if (ok) s.name = *v;
      else
        error(vloc(n->value, loc(n->key_node)), "scene name " + quote(*v) + " is not usable in file names",
              "use letters, digits, `_`, `-` and `.`");
    }
  }
  // Order matters: locations before objects (objects refer to them), objects before the
  // grasps' and the task's references are checked.
  auto section = [&](const char* k) { return f->find(k); };
  if (const Entry* e = section("robot")) robot(*e, s);
  if (const Entry* e = section("world")) world(*e, s);
  if (const Entry* e = section("locations")) locations(*e, s);
  if (const Entry* e = section("objects")) objects(*e, s);
  if (const Entry* e = section("else")) else_region(*e, s);
  if (const Entry* e = section("grasps")) grasps(*e, s);
  if (const Entry* e = section("costs")) costs(*e, s);
  if (const Entry* e = section("planner")) planner(*e, s);
  if (const Entry* e = section("task")) task(*e, s);

  // Cross references.
  std::vector<std::string> names;
  for (const Object& o : s.objects) names.push_back(o.name);
  for (const std::string& c : s.classes()) names.push_back(c);
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  for (const auto& [ref, where] : grasp_refs_) {
    if (std::binary_search(names.begin(), names.end(), ref)) continue;
    std::string h = did_you_mean(ref, names);
    error(where, "grasp applies to unknown object or class " + quote(ref),
          h.empty() ? "name object classes (from `objects[].classes`) or object names" : h);
  }
  if (!s.costs.joint_weights.empty() && !s.robot.joints.empty() &&
      s.costs.joint_weights.size() != s.robot.joints.size()) {
    error(joint_weights_loc_,
          "`joint_weights` has " + std::to_string(s.costs.joint_weights.size()) +
              (s.costs.joint_weights.size() == 1 ? " value" : " values") + " but `robot.joints` names " +
              std::to_string(s.robot.joints.size()) + " joints",
          "give one weight per planning joint, in the same order");
  }
  // Roadmap endpoints: home and one pre-grasp per (position, grasp); every roadmap plans
  // between every pair of them (docs/rscene.md "Limits").
  {
    const std::size_t samples = s.else_region ? static_cast<std::size_t>(s.else_region->samples) : 0;
    const std::size_t positions = s.locations.size() + samples;
    const std::size_t endpoints = 1 + positions * s.grasps.size();
    if (endpoints > limits::kMaxEndpoints)
      limit_error(grasps_loc_,
                  "the scene has " + std::to_string(endpoints) + " roadmap endpoints (1 + (" +
                      std::to_string(s.locations.size()) + " locations + " + std::to_string(samples) +
                      " Else samples) x " + std::to_string(s.grasps.size()) + " grasps); the limit is " +
                      std::to_string(limits::kMaxEndpoints),
                  "every roadmap plans a path between every two endpoints; use fewer locations, Else samples "
                  "or grasps");
  }
  diags.sort();
  if (diags.has_errors()) return std::nullopt;
  return s;
}

}  // namespace

std::optional<Scene> load_scene_text(const std::string& text, const std::string& path, const std::string& base_dir,
                                     FormulaManager& fm, Diagnostics& diags, SourceMap& sources,
                                     const LoadOptions& opts) {
  sources.add(path, text);
  std::error_code ec;
  fs::path dir = base_dir.empty() ? fs::current_path(ec) : fs::path(base_dir);
  dir = fs::absolute(dir, ec).lexically_normal();
  std::string d = dir.string();
  if (d.size() > 1 && d.back() == '/') d.pop_back();
  Loader loader(text, path, d, fm, opts);
  std::optional<Scene> s;
  try {
    s = loader.run();
  } catch (const std::exception& ex) {
    // A safety net: yaml-cpp may throw on inputs our checks did not foresee.
    loader.diags.error({path, 0, 0}, std::string("internal error while reading the scene: ") + ex.what());
    s.reset();
  }
  if (s) s->path = path;
  diags.append(loader.diags);
  return s;
}

std::optional<Scene> load_scene(const std::string& path, FormulaManager& fm, Diagnostics& diags, SourceMap& sources,
                                const LoadOptions& opts) {
  std::error_code ec;
  fs::path p(path);
  auto size = fs::file_size(p, ec);
  if (ec) {
    diags.error({path, 0, 0}, "cannot read the scene file: " + ec.message());
    return std::nullopt;
  }
  if (size > opts.max_file_bytes) {
    diags.error({path, 0, 0},
                "the scene file is too large (" + std::to_string(size) + " bytes; the limit is " +
                    std::to_string(opts.max_file_bytes) + ")",
                "a scene is a short YAML file; check that this is the right file");
    return std::nullopt;
  }
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    diags.error({path, 0, 0}, "cannot open the scene file");
    return std::nullopt;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  fs::path dir = fs::absolute(p, ec).parent_path();
  return load_scene_text(buf.str(), path, dir.string(), fm, diags, sources, opts);
}

}  // namespace rsc
