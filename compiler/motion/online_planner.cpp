// Run-time motion planning over a copy of a PRM (compiler/motion/online_planner.hpp).
#include "compiler/motion/online_planner.hpp"

#include <algorithm>
#include <tuple>
#include <utility>

namespace rsc::motion {

std::vector<std::uint32_t> insert_milestones(Roadmap& rm, const std::vector<Config>& qs, int neighbors,
                                             const CostMetric& metric) {
  const std::uint32_t dof = rm.dof;
  const auto n0 = static_cast<std::uint32_t>(rm.num_vertices());
  std::vector<std::uint32_t> ids;
  for (const Config& q : qs) {
    ids.push_back(static_cast<std::uint32_t>(rm.num_vertices()));
    rm.states.insert(rm.states.end(), q.begin(), q.end());
  }
  const std::size_t k = 2 * static_cast<std::size_t>(std::max(1, neighbors));
  std::vector<std::pair<double, std::uint32_t>> near;
  for (std::uint32_t id : ids) {
    near.clear();
    for (std::uint32_t v = 0; v < n0; ++v) near.emplace_back(metric(rm.state(id), rm.state(v), dof), v);
    const std::size_t kk = std::min(k, near.size());
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(kk), near.end());
    for (std::size_t j = 0; j < kk; ++j) rm.edges.push_back({near[j].second, id, near[j].first});
  }
  for (std::size_t a = 0; a < ids.size(); ++a)
    for (std::size_t b = a + 1; b < ids.size(); ++b)
      rm.edges.push_back({ids[a], ids[b], metric(rm.state(ids[a]), rm.state(ids[b]), dof)});
  rebuild_adjacency(rm);
  return ids;
}

std::optional<std::vector<Config>> plan_online(const Roadmap& base, const CostMetric& metric, const Config& from,
                                               const Config& to, const StateCheck& state_ok,
                                               const MotionCheck& motion_ok, const OnlineParams& params,
                                               OnlineStats* stats) {
  OnlineStats local;
  OnlineStats& st = stats ? *stats : local;
  if (from.size() != base.dof || to.size() != base.dof) return std::nullopt;
  if (!state_ok(from.data()) || !state_ok(to.data())) return std::nullopt;
  Roadmap rm = base;
  const std::vector<std::uint32_t> ends = insert_milestones(rm, {from, to}, params.neighbors, metric);
  const std::uint32_t a = ends[0], b = ends[1];
  EdgeKnowledge k(rm.edges.size());
  enum : std::uint8_t { Unknown = 0, Valid = 1, Invalid = 2 };
  std::vector<std::uint8_t> vertex(rm.num_vertices(), Unknown);
  vertex[a] = vertex[b] = Valid;
  const std::vector<char> no_positions;  // blockers are never recorded: no position obstacles
  auto drop_vertex = [&](std::uint32_t v) {
    vertex[v] = Invalid;
    for (std::uint32_t i = rm.adj_begin[v]; i < rm.adj_begin[v + 1]; ++i) k.coarse[rm.adj[i]] = EdgeKnowledge::Invalid;
  };
  auto fine_ok = [&](const double* x, const double* y) {
    return motion_ok(x, y, params.resolution) && motion_ok(x, y, params.recheck_resolution);
  };

  std::optional<Path> found;
  while (st.searches < params.max_searches) {
    ++st.searches;
    std::optional<Path> p = best_path(rm, k, metric, a, b, no_positions);
    if (!p) return std::nullopt;
    bool known = true;
    // Milestones first (one check each), then the unknown edges in path order; stop at the
    // first invalid one and search again.
    for (std::uint32_t v : p->vertices) {
      if (vertex[v] != Unknown) continue;
      ++st.states_checked;
      if (state_ok(rm.state(v))) {
        vertex[v] = Valid;
      } else {
        drop_vertex(v);
        known = false;
        break;
      }
    }
    if (!known) continue;
    for (std::uint32_t e : p->edges) {
      if (k.coarse[e] != EdgeKnowledge::Unknown) continue;
      ++st.edges_checked;
      const bool ok = motion_ok(rm.state(rm.edges[e].u), rm.state(rm.edges[e].v), params.resolution);
      k.coarse[e] = ok ? EdgeKnowledge::Valid : EdgeKnowledge::Invalid;
      if (!ok) {
        known = false;
        break;
      }
    }
    if (!known) continue;
    // The dense re-check (as the compiler re-checks witnesses at a quarter of the resolution).
    for (std::uint32_t e : p->edges) {
      if (k.fine[e] == EdgeKnowledge::Valid) continue;
      const bool ok = motion_ok(rm.state(rm.edges[e].u), rm.state(rm.edges[e].v), params.recheck_resolution);
      k.fine[e] = ok ? EdgeKnowledge::Valid : EdgeKnowledge::Invalid;
      if (!ok) {
        ++st.rechecks_failed;
        k.coarse[e] = EdgeKnowledge::Invalid;
        known = false;
        break;
      }
    }
    if (!known) continue;
    found = std::move(p);
    break;
  }
  if (!found) return std::nullopt;

  // Greedy shortcuts: from each kept vertex, the farthest later vertex reachable straight.
  const std::vector<std::uint32_t>& vs = found->vertices;
  std::vector<Config> out{rm.config(vs.front())};
  std::size_t tries = 0;
  for (std::size_t i = 0; i + 1 < vs.size();) {
    std::size_t next = i + 1;
    for (std::size_t j = vs.size() - 1; j > i + 1 && tries < params.shortcut_tries; --j) {
      ++tries;
      ++st.edges_checked;
      if (fine_ok(rm.state(vs[i]), rm.state(vs[j]))) {
        next = j;
        break;
      }
    }
    out.push_back(rm.config(vs[next]));
    i = next;
  }
  return out;
}

}  // namespace rsc::motion
