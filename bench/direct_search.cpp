// The campaign's independent k = 0 oracle (bench/direct_search.hpp).
#include "bench/direct_search.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <set>
#include <tuple>

#include "compiler/motion/online_planner.hpp"
#include "compiler/motion/roadmap.hpp"

namespace rsc::campaign {

namespace {

class StaticChecker : public motion::SpaceChecker {
 public:
  StaticChecker(const World& world, int shape, int grasp) : c_(world.make_checker()) {
    if (shape >= 0) c_->set_attached(shape, grasp);
  }
  bool valid(const Config& q) override { return c_->valid(q); }
  std::vector<std::uint32_t> colliding_positions(const Config&, const std::vector<std::uint32_t>&) override { return {}; }
  [[nodiscard]] std::size_t checks() const override { return static_cast<std::size_t>(c_->checks()); }

 private:
  std::unique_ptr<CollisionChecker> c_;
};

struct Node {
  std::vector<int> at;  // location per object
  int hand = -1;        // -1 home, else location * G + grasp (the pre-place it retreated to)
  std::vector<std::string> plan;
};

class Search {
 public:
  Search(const Scene& scene, const World& world, const std::vector<std::pair<int, int>>& goal, const DirectSearchOptions& o)
      : scene_(scene), world_(world), goal_(goal), opts_(o), checker_(world.make_checker()),
        metric_(motion::CostMetric::from(scene.costs)) {
    n_ = static_cast<int>(scene.objects.size());
    L_ = static_cast<int>(scene.locations.size());
    G_ = static_cast<int>(scene.grasps.size());
    res_ = scene.planner.resolution > 0 ? scene.planner.resolution : 0.01;
  }

  DirectSearchResult run() {
    DirectSearchResult r;
    Node start;
    for (const Object& o : scene_.objects) {
      if (o.initial < 0) return r;  // objects in Else: outside this oracle (the generator never does it)
      start.at.push_back(o.initial);
    }
    using Item = std::tuple<int, std::size_t, std::size_t>;  // (unmet goals + depth/4, depth, id)
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    std::vector<Node> nodes{start};
    std::set<std::pair<std::vector<int>, int>> seen{{start.at, start.hand}};
    open.emplace(unmet(start.at), 0, 0);
    if (unmet(start.at) == 0) {
      r.solvable = true;
      return r;
    }
    while (!open.empty()) {
      if (r.expansions >= opts_.max_expansions || plans_ >= opts_.max_plans) {
        r.exhausted = true;
        break;
      }
      const auto [score, depth, id] = open.top();
      open.pop();
      ++r.expansions;
      const Node cur = nodes[id];
      for (const Node& child : expand(cur)) {
        if (!seen.insert({child.at, child.hand}).second) continue;
        if (unmet(child.at) == 0) {
          r.solvable = true;
          r.plan = child.plan;
          r.plans = plans_;
          return r;
        }
        nodes.push_back(child);
        open.emplace(unmet(child.at) * 4 + static_cast<int>(depth + 1), depth + 1, nodes.size() - 1);
        if (plans_ >= opts_.max_plans) break;
      }
    }
    r.plans = plans_;
    return r;
  }

 private:
  [[nodiscard]] int unmet(const std::vector<int>& at) const {
    int u = 0;
    for (const auto& [i, l] : goal_) u += at[static_cast<std::size_t>(i)] == l ? 0 : 1;
    return u;
  }
  [[nodiscard]] bool occupied(const std::vector<int>& at, int l, int except) const {
    for (int j = 0; j < n_; ++j)
      if (j != except && at[static_cast<std::size_t>(j)] == l) return true;
    return false;
  }
  // Every occupied location has its supports occupied.
  [[nodiscard]] bool supported(const std::vector<int>& at) const {
    for (int j = 0; j < n_; ++j) {
      const int l = at[static_cast<std::size_t>(j)];
      if (l < 0) continue;
      for (int s : scene_.locations[static_cast<std::size_t>(l)].supported_by)
        if (!occupied(at, s, -1)) return false;
    }
    return true;
  }
  [[nodiscard]] Config hand_config(int hand) const {
    if (hand < 0) return world_.home();
    return *world_.pregrasp(static_cast<std::uint32_t>(hand / G_), hand % G_);
  }
  // The objects other than `except` where they stand.
  void set_objects(const std::vector<int>& at, int except) {
    std::vector<std::pair<int, Eigen::Isometry3d>> objs;
    for (int j = 0; j < n_; ++j)
      if (j != except && at[static_cast<std::size_t>(j)] >= 0)
        objs.emplace_back(world_.object_shape(j),
                          world_.object_shape_pose(j, world_.position_pose(static_cast<std::uint32_t>(at[static_cast<std::size_t>(j)]))));
    checker_->set_objects(std::move(objs));
  }
  const motion::Roadmap& roadmap(int shape, int grasp) {
    const auto key = std::pair(shape, grasp);
    if (auto it = roadmaps_.find(key); it != roadmaps_.end()) return it->second;
    motion::MotionSpace space;
    space.lower = world_.lower();
    space.upper = world_.upper();
    const World& w = world_;
    space.make_checker = [&w, shape, grasp]() -> std::unique_ptr<motion::SpaceChecker> {
      return std::make_unique<StaticChecker>(w, shape, grasp);
    };
    motion::RoadmapParams rp;
    rp.milestones = static_cast<std::size_t>(opts_.milestones);
    rp.neighbors = scene_.planner.neighbors;
    rp.seed = opts_.seed * 1000003u + static_cast<std::uint64_t>((shape + 2) * 64 + grasp + 2);
    rp.resolution = res_;
    rp.threads = 1;
    rp.metric = metric_;
    return roadmaps_.emplace(key, motion::build_roadmap(space, {}, rp)).first->second;
  }
  // A collision-free path from `from` to `to` among the objects of `at` (except `held`,
  // attached with `grasp` if >= 0). Memoised.
  bool motion_ok(const std::vector<int>& at, int held, int grasp, int from, int to) {
    auto key = std::tuple(at, held, grasp, from, to);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    ++plans_;
    const int shape = held >= 0 ? world_.object_shape(held) : -1;
    const motion::Roadmap& rm = roadmap(shape, grasp);
    set_objects(at, held);
    if (held >= 0) checker_->set_attached(shape, grasp);
    else checker_->clear_attached();
    CollisionChecker& c = *checker_;
    motion::OnlineParams op;
    op.neighbors = scene_.planner.neighbors;
    op.resolution = res_;
    op.recheck_resolution = res_ / 4;
    const Config a = hand_config(from), b = hand_config(to);
    bool ok = c.valid(a) && c.valid(b);
    if (ok)
      ok = motion::plan_online(
               rm, metric_, a, b, [&c](const double* q) { return c.valid(q); },
               [&c](const double* x, const double* y, double step) { return c.motion_valid(x, y, step); }, op)
               .has_value();
    checker_->clear_attached();
    memo_.emplace(std::move(key), ok);
    return ok;
  }
  // The primitive's approach (pre-grasp -> grasp) of object i at location l with grasp g,
  // free hand and holding i (lifted off its support), clear of the other objects of `at`.
  bool approach_ok(const std::vector<int>& at, int i, int l, int g) {
    const std::vector<Config>& path = world_.approach_path(i, static_cast<std::uint32_t>(l), g);
    if (path.empty()) return false;
    set_objects(at, i);
    bool ok = true;
    for (int pass = 0; pass < 2 && ok; ++pass) {
      if (pass == 1) {
        checker_->set_attached(world_.object_shape(i), g);
        Eigen::Isometry3d lift = Eigen::Isometry3d::Identity();
        lift.translation() = world_.position_pose(static_cast<std::uint32_t>(l)).rotation().col(2) * world_.options().place_lift;
        checker_->set_attached_offset(lift);
      }
      for (std::size_t k = 0; k + 1 < path.size() && ok; ++k) ok = checker_->motion_valid(path[k].data(), path[k + 1].data(), res_ / 4);
    }
    checker_->set_attached_offset(Eigen::Isometry3d::Identity());
    checker_->clear_attached();
    return ok;
  }

  std::vector<Node> expand(const Node& cur) {
    std::vector<Node> out;
    // Goal-directed order: objects with an unmet goal first.
    std::vector<int> order;
    for (const auto& [i, l] : goal_)
      if (cur.at[static_cast<std::size_t>(i)] != l) order.push_back(i);
    for (int i = 0; i < n_; ++i)
      if (std::find(order.begin(), order.end(), i) == order.end()) order.push_back(i);
    for (int i : order) {
      const int p = cur.at[static_cast<std::size_t>(i)];
      std::vector<int> without = cur.at;
      without[static_cast<std::size_t>(i)] = -1;
      if (!supported(without)) continue;  // something rests on it
      int goal_l = -1;
      for (const auto& [gi, gl] : goal_)
        if (gi == i) goal_l = gl;
      for (int g : scene_.grasps_for(i)) {
        if (!world_.pregrasp(static_cast<std::uint32_t>(p), g) || !world_.grasp_ok(i, static_cast<std::uint32_t>(p), g)) continue;
        if (!motion_ok(cur.at, -1, -1, cur.hand, p * G_ + g) || !approach_ok(cur.at, i, p, g)) continue;
        std::vector<int> targets;
        if (goal_l >= 0 && goal_l != p) targets.push_back(goal_l);
        for (int l = 0; l < L_; ++l)
          if (l != p && l != goal_l) targets.push_back(l);
        for (int l : targets) {
          if (occupied(cur.at, l, i)) continue;
          std::vector<int> next = without;
          next[static_cast<std::size_t>(i)] = l;
          if (!supported(next)) continue;
          if (!world_.pregrasp(static_cast<std::uint32_t>(l), g) || !world_.place_ok(i, static_cast<std::uint32_t>(l), g)) continue;
          if (plans_ >= opts_.max_plans) return out;
          if (!motion_ok(cur.at, i, g, p * G_ + g, l * G_ + g) || !approach_ok(next, i, l, g)) continue;
          Node child{next, l * G_ + g, cur.plan};
          const std::string on = scene_.objects[static_cast<std::size_t>(i)].name;
          child.plan.push_back("pick " + on + " at " + scene_.locations[static_cast<std::size_t>(p)].name + " with " +
                               scene_.grasps[static_cast<std::size_t>(g)].name);
          child.plan.push_back("place " + on + " at " + scene_.locations[static_cast<std::size_t>(l)].name);
          out.push_back(std::move(child));
          if (unmet(out.back().at) == 0) return out;
        }
      }
    }
    return out;
  }

  const Scene& scene_;
  const World& world_;
  std::vector<std::pair<int, int>> goal_;
  DirectSearchOptions opts_;
  std::unique_ptr<CollisionChecker> checker_;
  motion::CostMetric metric_;
  int n_ = 0, L_ = 0, G_ = 0;
  double res_ = 0.01;
  std::size_t plans_ = 0;
  std::map<std::pair<int, int>, motion::Roadmap> roadmaps_;
  std::map<std::tuple<std::vector<int>, int, int, int, int>, bool> memo_;
};

}  // namespace

DirectSearchResult direct_search(const Scene& scene, const World& world, const std::vector<std::pair<int, int>>& goal,
                                 const DirectSearchOptions& opts) {
  return Search(scene, world, goal, opts).run();
}

}  // namespace rsc::campaign
