// Scene generator of the soundness campaign (bench/scenegen.hpp).
#include "bench/scenegen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lang/rng.hpp"

namespace rsc::scenegen {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The UR5's gripper: fingers reach this far below the TCP (examples/robots/ur5).
constexpr double kFingers = 0.04;

using Rng = SplitMix64;  // the same sequence everywhere (lang/rng.hpp)

std::string num(double v) {
  if (std::abs(v) < 5e-5) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

struct Obj {
  std::string name;
  double sx = 0.04, sy = 0.04, sz = 0.1;
  std::vector<std::string> classes;
  int at = 0;
};
struct Loc {
  std::string name;
  double x = 0, y = 0, z = 0, yaw = 0;
  std::vector<int> supported_by;
};
struct Box {
  std::string name;
  double sx = 0, sy = 0, sz = 0, x = 0, y = 0, z = 0;
};
struct GraspSpec {
  std::string name;
  bool side = false;
  double z = 0;         // TCP offset from the shape centre along the object's z
  double distance = 0.1;
  std::vector<std::string> classes;
};

struct Builder {
  Rng rng;
  std::vector<Obj> objects;
  std::vector<Loc> locations;
  std::vector<Box> boxes;
  std::vector<GraspSpec> grasps;
  std::vector<std::pair<int, int>> goal;
  int k = 0;
  std::string algorithm;
  int samples = 2;
  int milestones = 600;

  // Top-grasp TCP offset (from the shape centre) for objects of height h: 3 cm below the
  // top, but the fingers stay 5 mm above the support and the TCP inside the top 5 mm.
  static double top_z(double h) { return std::min(std::max(h / 2 - 0.03, kFingers + 0.005 - h / 2), h / 2 - 0.005); }
  // Side-grasp TCP offset: 6 cm above the support (the wrist clears the table), at most
  // 1.5 cm below the top.
  static double side_z(double h) { return std::min(0.06, h - 0.015) - h / 2; }

  void add_top(double h, double distance) { grasps.push_back({"top", false, top_z(h), distance, {}}); }
  void add_side(double h, double distance, std::vector<std::string> classes) {
    grasps.push_back({"side", true, side_z(h), distance, std::move(classes)});
  }
  // Locations face the robot (yaw toward the base) so that a side grasp approaches from it.
  void add_loc(std::string name, double x, double y, double z = 0, std::vector<int> sup = {}) {
    locations.push_back({std::move(name), x, y, z, std::atan2(y, x), std::move(sup)});
  }

  // A random rearrangement goal: each object gets a distinct target location among
  // `allowed`, at least one different from where it starts; with probability 0.4 only
  // one or two of them are named in the task.
  void random_goal(const std::vector<int>& allowed) {
    const int n = static_cast<int>(objects.size());
    for (int attempt = 0; attempt < 64; ++attempt) {
      std::vector<int> pool = allowed;
      std::vector<int> target(static_cast<std::size_t>(n), -1);
      bool moved = false;
      for (int i = 0; i < n && !pool.empty(); ++i) {
        const int j = rng.below(static_cast<int>(pool.size()));
        target[static_cast<std::size_t>(i)] = pool[static_cast<std::size_t>(j)];
        pool.erase(pool.begin() + j);
        moved = moved || target[static_cast<std::size_t>(i)] != objects[static_cast<std::size_t>(i)].at;
      }
      if (!moved) continue;
      goal.clear();
      const bool subset = rng.chance(0.4);
      for (int i = 0; i < n; ++i) {
        const int t = target[static_cast<std::size_t>(i)];
        if (t < 0) continue;
        if (subset && t == objects[static_cast<std::size_t>(i)].at) continue;
        goal.emplace_back(i, t);
      }
      if (!goal.empty()) return;
    }
    // Fallback (never needed for the families below): move object 0 to a free location.
    goal.assign(1, {0, allowed.back()});
  }

  std::string text(const std::string& name, const std::string& ex, const std::string& comment) const {
    std::string t;
    t += "# " + comment + "\n";
    t += "rscene: 1\nname: " + name + "\n";
    t += "robot:\n  urdf: " + ex + "/robots/ur5/ur5.urdf\n  ee_link: tool0\n  tcp: {xyz: [0, 0, 0.07]}\n";
    t += "  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]\n";
    t += "  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]\n";
    t += "  allowed_collisions: [[forearm_link, wrist_2_link], [wrist_1_link, wrist_3_link]]\n";
    t += "world:\n  - {name: table, shape: {mesh: " + ex + "/meshes/table.stl}, pose: {xyz: [0.3, 0, 0]}}\n";
    for (const Box& b : boxes)
      t += "  - {name: " + b.name + ", shape: {box: [" + num(b.sx) + ", " + num(b.sy) + ", " + num(b.sz) +
           "]}, pose: {xyz: [" + num(b.x) + ", " + num(b.y) + ", " + num(b.z) + "]}}\n";
    t += "objects:\n";
    for (const Obj& o : objects) {
      t += "  - {name: " + o.name;
      if (!o.classes.empty()) {
        t += ", classes: [";
        for (std::size_t c = 0; c < o.classes.size(); ++c) t += (c ? ", " : "") + o.classes[c];
        t += "]";
      }
      t += ", shape: {box: [" + num(o.sx) + ", " + num(o.sy) + ", " + num(o.sz) + "]}, at: " +
           locations[static_cast<std::size_t>(o.at)].name + "}\n";
    }
    t += "locations:\n";
    for (const Loc& l : locations) {
      t += "  - {name: " + l.name + ", pose: {xyz: [" + num(l.x) + ", " + num(l.y) + ", " + num(l.z) + "], rpy: [0, 0, " +
           num(l.yaw) + "]}";
      if (!l.supported_by.empty()) {
        t += ", supported_by: [";
        for (std::size_t s = 0; s < l.supported_by.size(); ++s)
          t += (s ? ", " : "") + locations[static_cast<std::size_t>(l.supported_by[s])].name;
        t += "]";
      }
      t += "}\n";
    }
    t += "else: {pose: {xyz: [0.3, -0.45, 0]}, size: [0.4, 0.25], samples: " + std::to_string(samples) +
         ", min_separation: 0.1}\n";
    t += "grasps:\n";
    for (const GraspSpec& g : grasps) {
      t += "  - {name: " + g.name + ", frame: {xyz: [0, 0, " + num(g.z) + "], ";
      t += g.side ? "quat: [0.5, 0.5, 0.5, 0.5]}" : "rpy: [3.141592653589793, 0, 0]}";
      t += ", approach: [0, 0, 1], distance: " + num(g.distance);
      if (!g.classes.empty()) {
        t += ", classes: [";
        for (std::size_t c = 0; c < g.classes.size(); ++c) t += (c ? ", " : "") + g.classes[c];
        t += "]";
      }
      t += "}\n";
    }
    t += "costs: {grasp: 5, place: 5, per_radian: 1}\n";
    std::string f;
    for (const auto& [i, l] : goal)
      f += (f.empty() ? "" : " & ") + std::string("at(") + objects[static_cast<std::size_t>(i)].name + ", " +
           locations[static_cast<std::size_t>(l)].name + ")";
    t += "task: {formula: \"F(" + f + ")\", budget: 1000, human_moves: " + std::to_string(k) + "}\n";
    t += "planner: {algorithm: " + algorithm + ", milestones: " + std::to_string(milestones) +
         ", seed: " + std::to_string(1 + rng.s % 997) + ", threads: 1}\n";
    return t;
  }
};

// Rows of locations on the table, objects of one height and width, top grasp (and a side
// grasp for tall enough objects). `row` fills locations; returns their indices.
std::vector<int> make_row(Builder& b, int count, double x0, double y0, double spacing, double jitter) {
  std::vector<int> ids;
  for (int j = 0; j < count; ++j) {
    const double y = y0 + (j - (count - 1) / 2.0) * spacing;
    const double x = x0 + b.rng.uni(-jitter, jitter);
    ids.push_back(static_cast<int>(b.locations.size()));
    b.add_loc("l" + std::to_string(j + 1), x, y);
  }
  return ids;
}

void add_objects(Builder& b, int n, double h, bool side_class) {
  const double w = b.rng.uni(0.035, 0.05);
  for (int i = 0; i < n; ++i) {
    Obj o;
    o.name = std::string(1, static_cast<char>('a' + i));
    o.sx = w;
    o.sy = b.rng.uni(0.035, 0.05);
    o.sz = h;
    if (side_class) o.classes = {"tall"};
    o.at = i;
    b.objects.push_back(o);
  }
}

void grasps_for_height(Builder& b, double h, bool allow_side) {
  b.add_top(h, b.rng.uni(0.06, 0.18));
  if (allow_side && h >= 0.09 && b.rng.chance(0.5)) b.add_side(h, b.rng.uni(0.06, 0.14), {"tall"});
}

// Objects start at the first n locations of `ids` in a random order.
void shuffle_starts(Builder& b, const std::vector<int>& ids) {
  std::vector<int> pool = ids;
  for (Obj& o : b.objects) {
    const int j = b.rng.below(static_cast<int>(pool.size()));
    o.at = pool[static_cast<std::size_t>(j)];
    pool.erase(pool.begin() + j);
  }
}

void rows(Builder& b) {
  const int n = 2 + b.rng.below(2);
  const int m = n + 1 + b.rng.below(2);
  const double h = b.rng.uni(0.06, 0.18);
  const double spacing = b.rng.uni(0.07, 0.12);
  const auto ids = make_row(b, m, b.rng.uni(0.47, 0.6), b.rng.uni(-0.04, 0.1), spacing, 0.015);
  add_objects(b, n, h, true);
  grasps_for_height(b, h, true);
  shuffle_starts(b, ids);
  b.random_goal(ids);
}

void stacks(Builder& b) {
  const int n = 2 + b.rng.below(2);
  const double h = b.rng.uni(0.05, 0.1);
  const double spacing = b.rng.uni(0.08, 0.12);
  const int bases = n + b.rng.below(2);
  const auto ids = make_row(b, bases, b.rng.uni(0.47, 0.58), b.rng.uni(-0.04, 0.1), spacing, 0.0);
  // Stack locations on 1 or 2 of the bases: an object there rests on the one below.
  const int tops = 1 + b.rng.below(2);
  std::vector<int> stack_ids;
  for (int s = 0; s < tops; ++s) {
    const Loc& base = b.locations[static_cast<std::size_t>(ids[static_cast<std::size_t>(s)])];
    stack_ids.push_back(static_cast<int>(b.locations.size()));
    b.locations.push_back({"s" + std::to_string(s + 1), base.x, base.y, h, base.yaw, {ids[static_cast<std::size_t>(s)]}});
  }
  add_objects(b, n, h, true);
  grasps_for_height(b, h, true);
  // Objects start on the bases (the first n of them, shuffled).
  shuffle_starts(b, std::vector<int>(ids.begin(), ids.begin() + n));
  // Goal: an object that does not stand on base 1 goes on top of base 1 (so the one there
  // must stay or be replaced); sometimes a second object is named too.
  int base_obj = -1;
  for (int i = 0; i < n; ++i)
    if (b.objects[static_cast<std::size_t>(i)].at == ids[0]) base_obj = i;
  int mover = b.rng.below(n);
  if (mover == base_obj) mover = (mover + 1) % n;
  b.goal.emplace_back(mover, stack_ids[0]);
  if (tops > 1 && n > 2 && b.rng.chance(0.5)) {
    int second = 0;
    while (second == mover || second == base_obj) ++second;
    b.goal.emplace_back(second, stack_ids[1]);
  }
  std::sort(b.goal.begin(), b.goal.end());
}

void arches(Builder& b) {
  const double hs = b.rng.uni(0.07, 0.12);     // support height
  const double ws = b.rng.uni(0.035, 0.05);
  const double sep = b.rng.uni(0.1, 0.16);     // between the supports' centres
  const double ht = b.rng.uni(0.035, 0.05);    // the lying top block
  const double x0 = b.rng.uni(0.48, 0.56), y0 = b.rng.uni(-0.04, 0.04);
  b.add_loc("sup1", x0, y0 - sep / 2);
  b.add_loc("sup2", x0, y0 + sep / 2);
  b.locations.push_back({"top", x0, y0, hs, 0, {0, 1}});
  // Table locations where the blocks start, on the far side of the Else region.
  const double ty = b.rng.uni(0.24, 0.3);
  for (int j = 0; j < 3; ++j) {
    const double ang = 0.4 + 0.42 * j + b.rng.uni(-0.04, 0.04);  // far enough apart for the lying block
    const double r = b.rng.uni(0.5, 0.58);
    b.add_loc("t" + std::to_string(j + 1), r * std::cos(ang), std::max(ty, r * std::sin(ang)));
  }
  for (int i = 0; i < 2; ++i)
    b.objects.push_back({"w" + std::to_string(i + 1), ws, b.rng.uni(0.035, 0.05), hs, {"block", "white"}, 3 + i});
  b.objects.push_back({"black", 0.05, sep + b.rng.uni(0.05, 0.08), ht, {"block"}, 5});
  shuffle_starts(b, {3, 4, 5});
  // One top grasp for both heights (as examples/arch.rscene): the fingers clear the support
  // under the lying block; a side grasp for the supports.
  const double z = std::max(kFingers + 0.004 - ht / 2, std::min(0.02, ht / 2 + 0.004));
  b.grasps.push_back({"top", false, z, b.rng.uni(0.08, 0.18), {"block"}});
  if (hs >= 0.09 && b.rng.chance(0.5)) b.add_side(hs, b.rng.uni(0.06, 0.12), {"white"});
  b.goal = {{0, 0}, {1, 1}, {2, 2}};
}

void bins(Builder& b) {
  const int n = 2 + b.rng.below(2);
  const int m = n + 1;
  const double h = b.rng.uni(0.06, 0.16);
  const double t = b.rng.uni(0.008, 0.012);
  const double spacing = b.rng.uni(0.1, 0.13);
  const double x0 = b.rng.uni(0.48, 0.58);
  const auto ids = make_row(b, m, x0, b.rng.uni(-0.03, 0.08), spacing, 0.0);
  add_objects(b, n, h, true);
  // Dividers between neighbouring locations (each with probability 0.7, at least one).
  const double hd = b.rng.uni(0.03, 0.12);
  const double dx = b.rng.uni(0.1, 0.16);
  int made = 0;
  for (int j = 0; j + 1 < m; ++j) {
    if (!b.rng.chance(0.7) && !(j + 2 == m && made == 0)) continue;
    const Loc& a = b.locations[static_cast<std::size_t>(ids[static_cast<std::size_t>(j)])];
    const Loc& c = b.locations[static_cast<std::size_t>(ids[static_cast<std::size_t>(j + 1)])];
    b.boxes.push_back({"divider" + std::to_string(++made), dx, t, hd, (a.x + c.x) / 2, (a.y + c.y) / 2, hd / 2});
  }
  grasps_for_height(b, h, true);
  shuffle_starts(b, ids);
  b.random_goal(ids);
}

void shelves(Builder& b) {
  const int n = 2 + b.rng.below(2);
  const int m = n + 1;
  const double h = b.rng.uni(0.09, 0.14);
  const double spacing = b.rng.uni(0.09, 0.12);
  const double x0 = b.rng.uni(0.5, 0.58);
  // On the side away from the arm's home pose (the gripper hangs at y > 0 there).
  const auto ids = make_row(b, m, x0, b.rng.uni(-0.12, -0.05), spacing, 0.0);
  add_objects(b, n, h, true);
  // A board over the first one or two locations, on two posts beyond them: low (just above
  // the objects: only the side grasp reaches under it) or high (above the top pre-grasps:
  // an obstacle to the arm, not to the grasps).
  const int covered = 1 + b.rng.below(2);
  const Loc& first = b.locations[static_cast<std::size_t>(ids[0])];
  const Loc& last = b.locations[static_cast<std::size_t>(ids[static_cast<std::size_t>(covered - 1)])];
  const double top_distance = b.rng.uni(0.06, 0.16);
  const bool low = b.rng.chance(0.6);
  const double zs = low ? h + b.rng.uni(0.05, 0.12) : h + top_distance + b.rng.uni(0.25, 0.35);
  const double bx = b.rng.uni(0.1, 0.16);
  const double by = (last.y - first.y) + spacing * 0.9;
  const double cy = (first.y + last.y) / 2;
  const double cx = x0 - 0.03 + bx / 2;
  b.boxes.push_back({"board", bx, by, 0.012, cx, cy, zs + 0.006});
  for (int s = 0; s < 2; ++s)
    b.boxes.push_back({"post" + std::to_string(s + 1), 0.02, 0.02, zs, cx + bx / 2 - 0.01, cy + (s ? 1 : -1) * (by / 2 - 0.01), zs / 2});
  b.add_top(h, top_distance);
  b.add_side(h, b.rng.uni(0.06, 0.12), {"tall"});
  shuffle_starts(b, ids);
  b.random_goal(ids);
}

// A tower: positions t1 (on the table), t2 on t1 and t3 on t2, three blocks of one size on
// table locations beside it, and a task that builds the tower from the bottom (all three
// levels, or the lower two). Short approaches against the stacked heights are the point:
// the top approach distance is drawn from 5-14 cm while the finished tower is 3 blocks
// tall, so holding a block over a level that is occupied collides unless it goes higher.
void towers(Builder& b) {
  const double h = b.rng.uni(0.05, 0.07);  // the fingers (4 cm) stay above the support: h >= 4.5 cm
  const double w = b.rng.uni(0.035, 0.045);
  const double x0 = b.rng.uni(0.47, 0.56), y0 = b.rng.uni(-0.06, 0.06);
  b.add_loc("t1", x0, y0);
  b.locations.push_back({"t2", x0, y0, h, std::atan2(y0, x0), {0}});
  b.locations.push_back({"t3", x0, y0, 2 * h, std::atan2(y0, x0), {1}});
  // Table locations on an arc beside the tower, far enough apart.
  const double spacing = b.rng.uni(0.09, 0.12);
  const double r = b.rng.uni(0.42, 0.5);
  const double side = b.rng.chance(0.5) ? 1.0 : -1.0;
  std::vector<int> table;
  for (int j = 0; j < 4; ++j) {
    const double ang = std::atan2(y0, x0) + side * (0.35 + j * spacing / r);
    table.push_back(static_cast<int>(b.locations.size()));
    b.add_loc("b" + std::to_string(j + 1), r * std::cos(ang), r * std::sin(ang));
  }
  for (int i = 0; i < 3; ++i) {
    Obj o;
    o.name = std::string(1, static_cast<char>('a' + i));
    o.sx = w;
    o.sy = w;
    o.sz = h;
    b.objects.push_back(o);
  }
  shuffle_starts(b, {table[0], table[1], table[2], table[3]});
  b.add_top(h, b.rng.uni(0.05, 0.14));
  // Build the tower in a random order of the blocks: all three levels, or the lower two.
  std::vector<int> order{0, 1, 2};
  for (int i = 2; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(b.rng.below(i + 1))]);
  const int levels = b.rng.chance(0.6) ? 3 : 2;
  for (int l = 0; l < levels; ++l) b.goal.emplace_back(order[static_cast<std::size_t>(l)], l);
  std::sort(b.goal.begin(), b.goal.end());
}

}  // namespace

const char* to_string(Family f) {
  switch (f) {
    case Family::Rows: return "rows";
    case Family::Stacks: return "stacks";
    case Family::Arches: return "arches";
    case Family::Bins: return "bins";
    case Family::Shelves: return "shelves";
    case Family::Towers: return "towers";
  }
  return "?";
}

GenScene generate(Family family, std::uint64_t seed, const std::string& examples_dir) {
  Builder b;
  b.rng.s = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(family) * 0xD1B54A32D192ED03ull + 1;
  b.rng.next();
  b.k = b.rng.below(4);
  b.algorithm = b.rng.chance(0.5) ? "recursive" : "start-goal";
  b.samples = 1 + b.rng.below(4);
  b.milestones = 500 + 100 * b.rng.below(5);
  switch (family) {
    case Family::Rows: rows(b); break;
    case Family::Stacks: stacks(b); break;
    case Family::Arches: arches(b); break;
    case Family::Bins: bins(b); break;
    case Family::Shelves: shelves(b); break;
    case Family::Towers: towers(b); break;
  }
  GenScene g;
  g.family = family;
  g.seed = seed;
  g.name = std::string(to_string(family)) + "_" + std::to_string(seed);
  g.k = b.k;
  g.algorithm = b.algorithm;
  g.goal = b.goal;
  std::string grasps;
  for (const GraspSpec& gs : b.grasps) grasps += (grasps.empty() ? "" : "+") + gs.name + " " + num(gs.distance);
  g.summary = std::to_string(b.objects.size()) + " objects (h " + num(b.objects[0].sz) + "), " +
              std::to_string(b.locations.size()) + " locations, " + std::to_string(b.boxes.size()) + " static boxes, grasps " +
              grasps + ", " + std::to_string(b.samples) + " Else samples, k " + std::to_string(b.k) + ", " + b.algorithm +
              ", " + std::to_string(b.milestones) + " milestones";
  g.text = b.text(g.name, examples_dir,
                  std::string("Generated by bench/scenegen.cpp: family ") + to_string(family) + ", seed " +
                      std::to_string(seed) + ". " + g.summary);
  return g;
}

}  // namespace rsc::scenegen
