// The table-level rules (rsc/rules.hpp).
#include "rsc/rules.hpp"

#include <algorithm>
#include <limits>
#include <tuple>

namespace rsc::rt {

bool supports_hold(const StrategyTable& t, const AbstractState& v) {
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  if (t.supported_by.size() != L) return true;
  for (std::uint32_t l : v.loc) {
    if (l >= L) continue;
    for (std::uint32_t s : t.supported_by[l])
      if (std::find(v.loc.begin(), v.loc.end(), s) == v.loc.end()) return false;
  }
  return true;
}

std::uint64_t robot_in_the_way(const StrategyTable& t, const AbstractState& v, std::uint32_t target) {
  if (t.robot_blocks.empty()) return 0;
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  RobotBlock key;
  key.target = target;
  switch (v.ee.kind) {
    case EeKind::Home: break;
    case EeKind::Else: return 0;
    case EeKind::Hover:
      if (v.ee.location >= L) return 0;  // at an Else sample: which one is not known
      key.place = RobotBlock::Place::PreGrasp;
      key.location = v.ee.location;
      key.grasp = v.ee.grasp;
      break;
    case EeKind::At:
      if (v.ee.object >= v.loc.size() || v.loc[v.ee.object] >= L) return 0;  // the object in Else: unknown
      key.place = RobotBlock::Place::PreGrasp;
      key.location = v.loc[v.ee.object];
      key.grasp = v.ee.grasp;
      break;
    case EeKind::Location: {
      key.place = RobotBlock::Place::PrePlace;
      key.location = v.ee.location;
      bool holding = false;
      for (std::uint32_t j = 0; j < v.loc.size() && !holding; ++j)
        if (v.loc[j] > L) key.held = j, key.grasp = v.loc[j] - L - 1, holding = true;
      if (!holding) return 0;
      break;
    }
  }
  const auto it = std::lower_bound(t.robot_blocks.begin(), t.robot_blocks.end(), key,
                                   [](const RobotBlock& a, const RobotBlock& b) {
                                     return std::tie(a.place, a.location, a.grasp, a.held, a.target) <
                                            std::tie(b.place, b.location, b.grasp, b.held, b.target);
                                   });
  if (it == t.robot_blocks.end() || std::tie(it->place, it->location, it->grasp, it->held, it->target) !=
                                        std::tie(key.place, key.location, key.grasp, key.held, key.target))
    return 0;
  return it->objects;
}

std::vector<HumanMove> human_moves(const StrategyTable& t, const AbstractState& v) {
  const auto L = static_cast<std::uint32_t>(t.locations.size());
  std::vector<HumanMove> out;
  for (std::uint32_t i = 0; i < v.loc.size(); ++i) {
    if (v.loc[i] > L) continue;  // in the hand
    for (std::uint32_t k = 0; k <= L; ++k) {
      const std::uint32_t target = k == 0 ? L : k - 1;  // Else first, then the locations (as the game)
      if (target < L && std::find(v.loc.begin(), v.loc.end(), target) != v.loc.end()) continue;  // occupied (or itself)
      if (target < L && ((robot_in_the_way(t, v, target) >> i) & 1u) != 0) continue;  // the robot is in the way
      HumanMove m{i, target, v};
      m.to.loc[i] = target;
      m.to.ee = ee_after_move(v.ee, i, v.loc[i]);
      if (supports_hold(t, m.to)) out.push_back(std::move(m));
    }
  }
  return out;
}

std::pair<std::size_t, std::size_t> row_range(const StrategyTable& t, std::uint32_t s, std::uint32_t q) {
  const auto lo = std::lower_bound(t.rows.begin(), t.rows.end(), std::pair(s, q),
                                   [](const Row& r, const auto& k) { return std::pair(r.state, r.q) < k; });
  auto hi = lo;
  while (hi != t.rows.end() && hi->state == s && hi->q == q) ++hi;
  return {static_cast<std::size_t>(lo - t.rows.begin()), static_cast<std::size_t>(hi - t.rows.begin())};
}

const Row* find_row(const StrategyTable& t, std::uint32_t s, std::uint32_t q, std::uint32_t h) {
  const auto [lo, hi] = row_range(t, s, q);
  for (std::size_t i = lo; i < hi; ++i)
    if (t.rows[i].h == h) return &t.rows[i];
  return nullptr;
}

bool Values::accepting(std::uint32_t q) const { return q < t_.dfa.accepting.size() && t_.dfa.accepting[q] != 0; }

double Values::robot(const AbstractState& v, std::uint32_t q, std::uint32_t h) const {
  if (accepting(q)) return 0;
  const int s = ex_.state_index(v);
  const Row* r = s < 0 ? nullptr : find_row(t_, static_cast<std::uint32_t>(s), q, h);
  return r ? r->value : std::numeric_limits<double>::infinity();
}

bool Values::known(const AbstractState& to, std::uint32_t q_to) const {
  return accepting(q_to) || ex_.state_index(to) >= 0;
}

double Values::human(const AbstractState& v, std::uint32_t q, std::uint32_t h) {
  if (accepting(q)) return 0;
  const int s = ex_.state_index(v);
  if (s < 0) return std::numeric_limits<double>::infinity();
  const auto key = std::make_tuple(static_cast<std::uint32_t>(s), q, h);
  if (const auto it = memo_.find(key); it != memo_.end()) return it->second;
  double best = robot(v, q, h);
  if (h > 0)
    for (const HumanMove& m : human_moves(t_, v)) {
      const std::uint32_t q2 = ex_.step(q, ex_.letter(m.to));
      if (known(m.to, q2)) best = std::max(best, human(m.to, q2, h - 1));
    }
  memo_.emplace(key, best);
  return best;
}

}  // namespace rsc::rt
