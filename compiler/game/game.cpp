// The min-max reachability game of docs/semantics.md "The game" (paper Sec. V-A, its ref. [6]),
// built on the fly and solved layer by layer with a Dijkstra-style propagation.
#include "compiler/game/game.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <queue>
#include <unordered_map>

#include "compiler/game/game_builder.hpp"

namespace rsc {

using namespace game_detail;


std::uint32_t dfa_step(const Dfa& dfa, std::uint32_t q, std::uint64_t letter) { return dfa.step(q, letter); }

GameOptions GameOptions::from_scene(const Scene& scene) {
  GameOptions o;
  o.human_moves = scene.task.human_moves;
  o.budget = scene.task.budget;
  return o;
}

std::int64_t GameSolution::find_block(std::uint64_t lp, std::uint32_t q) const {
  if (block_table_.empty()) return -1;
  const std::size_t mask = block_table_.size() - 1;
  const std::uint64_t h = mix(lp, q);
  const std::uint64_t tag = h >> 32;
  for (std::size_t slot = h & mask;; slot = (slot + 1) & mask) {
    const std::uint64_t e = block_table_[slot];
    if (e == 0) return -1;
    const std::uint32_t i = static_cast<std::uint32_t>(e) - 1;
    if ((e >> 32) == tag && block_lp_[i] == lp && block_q_[i] == q) return static_cast<std::int64_t>(i);
  }
}

StateId GameSolution::key(StateId s) const { return reduced_ ? abs_->canonical(s) : s; }

std::int64_t GameSolution::find(StateId s, std::uint32_t q) const {
  s = key(s);
  if (!pair_table_.empty()) {
    const std::size_t mask = pair_table_.size() - 1;
    const std::uint64_t h = mix(s, q);
    const std::uint64_t tag = h >> 32;
    for (std::size_t slot = h & mask;; slot = (slot + 1) & mask) {
      const std::uint64_t e = pair_table_[slot];
      if (e == 0) return -1;
      const std::uint32_t i = static_cast<std::uint32_t>(e) - 1;
      if ((e >> 32) == tag && key_state_[i] == s && key_q_[i] == q) return static_cast<std::int64_t>(i);
    }
  }
  const std::int64_t b = find_block(s / ee_radix_, q);
  if (b < 0) return -1;
  const std::uint32_t e = slots_[static_cast<std::size_t>(b) * ee_radix_ + s % ee_radix_];
  return e == 0 ? -1 : static_cast<std::int64_t>(e - 1);
}

bool GameSolution::accepting(std::uint32_t q) const {
  const Dfa& d = abs_->dfa();
  return q < d.accepting.size() && d.accepting[q] != 0;
}

std::uint32_t GameSolution::step(std::uint32_t q, StateId s) const { return dfa_step(abs_->dfa(), q, abs_->label(s)); }

double GameSolution::robot_value(StateId s, std::uint32_t q, int h) const {
  if (accepting(q)) return 0;
  const std::int64_t x = find(s, q);
  if (x < 0 || h < 0 || h >= static_cast<int>(robot_val_.size())) return kInfinity;
  return robot_val_[h][static_cast<std::size_t>(x)];
}

double GameSolution::human_value(StateId s, std::uint32_t q, int h) const {
  if (accepting(q)) return 0;
  const std::int64_t x = find(s, q);
  if (x < 0 || h < 0 || h >= static_cast<int>(human_val_.size())) return kInfinity;
  return human_val_[h][static_cast<std::size_t>(x)];
}

std::optional<StrategyRow> GameSolution::choice(StateId s, std::uint32_t q, int h) const {
  if (accepting(q)) return std::nullopt;
  s = key(s);
  const std::int64_t x = find(s, q);
  if (x < 0 || h < 0 || h >= static_cast<int>(choice_.size())) return std::nullopt;
  const std::uint16_t c = choice_[h][static_cast<std::size_t>(x)];
  if (c == kNone) return std::nullopt;
  std::vector<RobotEdge> edges;
  abs_->robot_actions(s, edges, true);
  if (c >= edges.size()) return std::nullopt;
  RobotEdge& e = edges[c];
  StrategyRow row;
  row.state = s;
  row.q = q;
  row.h = h;
  row.action = e.action;
  row.next = key(e.to);
  row.next_q = step(q, e.to);
  row.cost = e.cost;
  row.value = robot_val_[h][static_cast<std::size_t>(x)];
  row.roadmap = e.roadmap;
  row.witnesses = std::move(e.witnesses);
  row.argmax = e.argmax;
  return row;
}

void GameBuilder::grow_blocks() {
  std::vector<std::uint64_t>& t = sol_.block_table_;
  const std::size_t size = t.empty() ? 1024 : t.size() * 2;
  t.assign(size, 0);
  const std::size_t mask = size - 1;
  for (std::size_t i = 0; i < sol_.block_lp_.size(); ++i) {
    const std::uint64_t h = mix(sol_.block_lp_[i], sol_.block_q_[i]);
    std::size_t slot = h & mask;
    while (t[slot] != 0) slot = (slot + 1) & mask;
    t[slot] = ((h >> 32) << 32) | static_cast<std::uint64_t>(i + 1);
  }
}

std::uint32_t GameBuilder::block(std::uint64_t lp, std::uint32_t q) {
  if ((sol_.block_lp_.size() + 1) * 2 > sol_.block_table_.size()) grow_blocks();
  std::vector<std::uint64_t>& t = sol_.block_table_;
  const std::size_t mask = t.size() - 1;
  const std::uint64_t h = mix(lp, q);
  const std::uint64_t tag = h >> 32;
  std::size_t slot = h & mask;
  for (;; slot = (slot + 1) & mask) {
    const std::uint64_t e = t[slot];
    if (e == 0) break;
    const std::uint32_t i = static_cast<std::uint32_t>(e) - 1;
    if ((e >> 32) == tag && sol_.block_lp_[i] == lp && sol_.block_q_[i] == q) return i;
  }
  sol_.block_lp_.push_back(lp);
  sol_.block_q_.push_back(q);
  sol_.slots_.resize(sol_.slots_.size() + sol_.ee_radix_, 0);
  hb_begin_.push_back(kNotYet);
  hb_count_.push_back(0);
  t[slot] = (tag << 32) | static_cast<std::uint64_t>(sol_.block_lp_.size());
  return static_cast<std::uint32_t>(sol_.block_lp_.size() - 1);
}

std::uint32_t GameBuilder::pair_in(std::uint32_t b, std::uint32_t ee) {
  std::uint32_t& slot = sol_.slots_[static_cast<std::size_t>(b) * sol_.ee_radix_ + ee];
  if (slot == 0) {
    sol_.key_state_.push_back(sol_.block_lp_[b] * sol_.ee_radix_ + ee);
    sol_.key_q_.push_back(sol_.block_q_[b]);
    sol_.pair_block_.push_back(b);
    slot = static_cast<std::uint32_t>(sol_.key_state_.size());
  }
  return slot - 1;
}

void GameBuilder::human_targets(std::uint32_t b, StateId v) {
  if (hb_begin_[b] != kNotYet) return;
  std::vector<HumanEdge> hedges;
  abs_.human_actions(v, hedges, /*robot_in_the_way=*/false);
  const std::uint32_t q = sol_.block_q_[b];
  std::vector<HumanTarget> out;
  out.reserve(hedges.size());
  for (const HumanEdge& e : hedges) {
    out.push_back({block(e.to / sol_.ee_radix_, step(q, e.label)), static_cast<std::uint32_t>(e.object),
                   static_cast<std::int32_t>(e.target)});
  }
  hb_begin_[b] = hb_.size();
  hb_count_[b] = static_cast<std::uint32_t>(out.size());
  hb_.insert(hb_.end(), out.begin(), out.end());
}

std::uint32_t GameBuilder::step(std::uint32_t q, std::uint64_t letter) {
  auto& cache = step_cache_[q];
  const auto it = cache.find(letter);
  if (it != cache.end()) return it->second;
  const std::uint32_t r = dfa_step(dfa_, q, letter);
  cache.emplace(letter, r);
  return r;
}

bool GameBuilder::explore(Diagnostics& diags) {
  const int k = opts_.human_moves;
  const std::uint64_t per_pair = static_cast<std::uint64_t>(k + 1) * 2;
  step_cache_.assign(dfa_.num_states, {});
  sol_.ee_radix_ = abs_.ee_radix();
  const std::uint64_t R = sol_.ee_radix_;
  const StateId v0 = abs_.initial();
  const std::uint32_t q0 = dfa_step(dfa_, dfa_.initial, abs_.label(v0));
  sol_.start_state = v0;
  sol_.start_q = q0;
  // Forward robot edges (CSR by pair, the action index being the position within the pair's
  // range): successor pair and cost id.
  BigVector<std::uint32_t> fwd;
  BigVector<std::uint16_t> fwd_cost;
  // Reservations are virtual until touched: size them for the whole estimate (capped).
  {
    const std::uint64_t est_pairs = std::min<std::uint64_t>(opts_.max_game_nodes / per_pair + 1, 1u << 26);
    const std::uint64_t est = std::min<std::uint64_t>(est_pairs, abs_.count_valid_states() * dfa_.num_states);
    sol_.key_state_.reserve(est);
    sol_.key_q_.reserve(est);
    sol_.pair_block_.reserve(est);
    const auto n_obj = static_cast<std::uint64_t>(abs_.num_objects());
    const auto n_loc = static_cast<std::uint64_t>(abs_.num_locations());
    const std::uint64_t cap = std::uint64_t{1} << 28;  // elements
    fwd.reserve(std::min(cap, est * (n_obj * static_cast<std::uint64_t>(abs_.num_grasps()) + n_loc + 1)));
    fwd_cost.reserve(fwd.capacity());
  }
  pair_in(block(v0 / R, q0), static_cast<std::uint32_t>(v0 % R));
  std::vector<RobotEdge> redges;
  BigVector<std::uint64_t> fwd_begin{0};
  for (std::size_t x = 0; x < sol_.key_state_.size(); ++x) {
    const StateId v = sol_.key_state_[x];
    const std::uint32_t q = sol_.key_q_[x];
    const std::uint32_t b = sol_.pair_block_[x];
    const std::uint64_t lp = v / R;
    if (!accepting(q)) {
      abs_.robot_actions(v, redges);
      for (std::size_t a = 0; a < redges.size(); ++a) {
        const RobotEdge& e = redges[a];
        const std::uint32_t q2 = step(q, e.label);
        const std::uint64_t lp2 = e.to / R;
        const std::uint32_t b2 = (lp2 == lp && q2 == q) ? b : block(lp2, q2);
        const std::uint32_t c = costs_.id(e.cost);
        if (c == game_detail::CostTable::kMax) {
          diags.limit_error({}, "game: more than " + std::to_string(game_detail::CostTable::kMax) +
                                    " distinct action costs, the most the solver's edges can name",
                            "reduce the number of locations, grasps or Else samples (each pair of them has its own costs)");
          return false;
        }
        fwd.push_back(pair_in(b2, static_cast<std::uint32_t>(e.to % R)));
        fwd_cost.push_back(static_cast<std::uint16_t>(c));
      }
      if (k > 0) {
        human_targets(b, v);
        const auto ee = static_cast<std::uint32_t>(v % R);
        const std::uint64_t hb = hb_begin_[b];
        const bool robot_blocks = abs_.has_robot_blocks();
        const Abstraction::RobotPlace place = robot_blocks ? abs_.robot_place(v) : Abstraction::RobotPlace{};
        for (std::uint32_t j = 0; j < hb_count_[b]; ++j) {
          const HumanTarget t = hb_[hb + j];
          if (robot_blocks && abs_.in_the_way(place, static_cast<int>(t.object), t.target)) continue;
          const auto o = static_cast<int>(t.object);
          pair_in(t.block, abs_.ee_after_move(ee, o, abs_.loc_of(v, o)));
        }
        human_edges_ += hb_count_[b];
      }
    }
    fwd_begin.push_back(fwd.size());
    if (sol_.key_state_.size() * per_pair > opts_.max_game_nodes) {
      diags.limit_error({}, "game: the explored game exceeds the limit of " + std::to_string(opts_.max_game_nodes) +
                          " nodes (more than " + std::to_string(sol_.key_state_.size()) + " (state, DFA state) pairs x " +
                          std::to_string(per_pair) + ")",
                  "reduce the number of objects or locations, the human budget k, or raise the node limit (GameOptions::max_game_nodes, `rsc compile --max-states`)");
      return false;
    }
  }
  const std::size_t n = sol_.key_state_.size();
  // Renumber the pairs block by block, end-effector values in order: the robot motions of
  // a state change only its end-effector digit, so their successors get nearby indices,
  // which keeps the propagation's memory accesses local.
  std::vector<std::uint32_t> perm(n);
  {
    std::vector<StateId> ks;
    std::vector<std::uint32_t> kq, kb;
    ks.reserve(n);
    kq.reserve(n);
    kb.reserve(n);
    block_first_.assign(sol_.block_lp_.size() + 1, 0);
    for (std::size_t bi = 0; bi < sol_.block_lp_.size(); ++bi) {
      block_first_[bi] = static_cast<std::uint32_t>(ks.size());
      for (std::uint64_t ee = 0; ee < R; ++ee) {
        std::uint32_t& slot = sol_.slots_[bi * R + ee];
        if (slot == 0) continue;
        const std::uint32_t old = slot - 1;
        perm[old] = static_cast<std::uint32_t>(ks.size());
        ks.push_back(sol_.key_state_[old]);
        kq.push_back(sol_.key_q_[old]);
        kb.push_back(static_cast<std::uint32_t>(bi));
        slot = static_cast<std::uint32_t>(ks.size());
      }
    }
    block_first_.back() = static_cast<std::uint32_t>(ks.size());
    sol_.key_state_ = std::move(ks);
    sol_.key_q_ = std::move(kq);
    sol_.pair_block_ = std::move(kb);
  }
  start_ = perm[0];
  // Reverse robot edges by counting sort on the successor.
  rev_begin_.assign(n + 1, 0);
  for (const std::uint32_t succ : fwd) ++rev_begin_[perm[succ] + 1];
  for (std::size_t i = 0; i < n; ++i) rev_begin_[i + 1] += rev_begin_[i];
  rev_.resize(fwd.size());
  {
    std::vector<std::uint64_t> fill(rev_begin_.begin(), rev_begin_.end() - 1);
    for (std::size_t x = 0; x < n; ++x) {
      for (std::uint64_t e = fwd_begin[x]; e < fwd_begin[x + 1]; ++e) {
        rev_[fill[perm[fwd[e]]]++] = {perm[x], static_cast<std::uint16_t>(e - fwd_begin[x]), fwd_cost[e]};
      }
    }
  }
  const std::size_t robot_edges = fwd.size();
  BigVector<std::uint32_t>().swap(fwd);
  BigVector<std::uint16_t>().swap(fwd_cost);
  GameStats& st = sol_.stats;
  st.product = n;
  st.game_nodes = n * per_pair;
  st.robot_edges = robot_edges;
  st.human_edges = human_edges_;
  std::vector<StateId> states(sol_.key_state_);
  std::sort(states.begin(), states.end());
  st.states = static_cast<std::uint64_t>(std::unique(states.begin(), states.end()) - states.begin());
  return true;
}

void GameBuilder::solve() {
  const int k = opts_.human_moves;
  const std::size_t n = sol_.key_state_.size();
  sol_.robot_val_.assign(k + 1, {});  // filled per layer below
  sol_.human_val_.assign(k + 1, {});
  sol_.choice_.assign(k + 1, {});
  BigVector<LayerNode> node;
  MonotoneQueue pq;
  std::uint64_t finite = 0;
  for (int h = 0; h <= k; ++h) {
    node.assign(n, LayerNode{kInfinity, -kInfinity, kNone, 0});
    // Best human move into the finished layer h-1 (-inf: none). Block by block, one human
    // target at a time: the pairs of a block and those of a target block are contiguous.
    if (h > 0) {
      const std::vector<double>& Hp = sol_.human_val_[h - 1];
      const std::uint64_t R = sol_.ee_radix_;
      const bool robot_blocks = abs_.has_robot_blocks();
      std::vector<Abstraction::RobotPlace> places;  // per pair of the block: where the robot is
      for (std::size_t b = 0; b + 1 < block_first_.size(); ++b) {
        if (hb_begin_[b] == kNotYet) continue;
        const std::uint32_t lo = block_first_[b];
        const std::uint32_t hi = block_first_[b + 1];
        const std::uint64_t hb = hb_begin_[b];
        if (lo == hi) continue;
        if (robot_blocks) {
          places.resize(hi - lo);
          for (std::uint32_t x = lo; x < hi; ++x) places[x - lo] = abs_.robot_place(sol_.key_state_[x]);
        }
        for (std::uint32_t j = 0; j < hb_count_[b]; ++j) {
          const HumanTarget t = hb_[hb + j];
          const std::uint32_t* target = &sol_.slots_[static_cast<std::size_t>(t.block) * R];
          const bool check = robot_blocks && t.target >= 0;
          const auto o = static_cast<int>(t.object);
          const int from = abs_.loc_of(sol_.key_state_[lo], o);  // the same for the whole block
          for (std::uint32_t x = lo; x < hi; ++x) {
            if (check && abs_.in_the_way(places[x - lo], o, t.target)) continue;
            const auto ee = static_cast<std::uint32_t>(sol_.key_state_[x] % R);
            const double hy = Hp[target[abs_.ee_after_move(ee, o, from)] - 1];
            if (hy > node[x].m) node[x].m = hy;
          }
        }
      }
    }
    pq.reset();
    for (std::size_t x = 0; x < n; ++x) {
      if (accepting(sol_.key_q_[x])) {
        node[x] = LayerNode{0, -kInfinity, kNone, 1};  // robot settled; human pushed
        pq.push(0.0, static_cast<std::uint32_t>(x), 1);
      }
    }
    finite += propagate_layer(node.data(), rev_begin_.data(), rev_.data(), costs_, pq);
    // Robot nodes never settled keep R = inf and no choice.
    std::vector<double>& R = sol_.robot_val_[h];
    std::vector<double>& H = sol_.human_val_[h];
    std::vector<std::uint16_t>& C = sol_.choice_[h];
    R.resize(n);
    H.resize(n);
    C.resize(n);
    for (std::size_t x = 0; x < n; ++x) {
      const bool ok = (node[x].settled & 1u) != 0;
      R[x] = ok ? node[x].r : kInfinity;
      H[x] = (node[x].settled & 2u) != 0 ? std::max(node[x].r, node[x].m) : kInfinity;
      C[x] = (ok && !accepting(sol_.key_q_[x])) ? node[x].choice : kNone;
    }
  }
  sol_.stats.settled = finite;
  sol_.value = sol_.human_val_[k][start_];
  sol_.winning = sol_.value <= opts_.budget;
}

void GameBuilder::extract_rows() {
  const int k = opts_.human_moves;
  const std::size_t n = sol_.key_state_.size();
  std::vector<std::vector<std::uint8_t>> seen(k + 1, std::vector<std::uint8_t>(n, 0));  // bit0 human, bit1 robot
  std::vector<std::pair<std::uint32_t, int>> stack{{start_, k}};
  seen[k][start_] |= 1u;
  std::vector<HumanEdge> hedges;
  while (!stack.empty()) {
    const auto [x, h] = stack.back();
    stack.pop_back();
    const StateId v = sol_.key_state_[x];
    const std::uint32_t q = sol_.key_q_[x];
    if (accepting(q)) continue;
    // Human moves.
    if (h > 0) {
      abs_.human_actions(v, hedges);
      for (const HumanEdge& e : hedges) {
        const std::int64_t y = sol_.find(e.to, sol_.step(q, e.to));
        if (y >= 0 && (seen[h - 1][y] & 1u) == 0) {
          seen[h - 1][y] |= 1u;
          stack.emplace_back(static_cast<std::uint32_t>(y), h - 1);
        }
      }
    }
    // Pass: the robot node (x, h).
    if ((seen[h][x] & 2u) != 0) continue;
    seen[h][x] |= 2u;
    std::optional<StrategyRow> row = sol_.choice(v, q, h);
    if (!row) continue;
    const std::int64_t y = sol_.find(row->next, row->next_q);
    sol_.rows.push_back(std::move(*row));
    if (y >= 0 && (seen[h][y] & 1u) == 0) {
      seen[h][y] |= 1u;
      stack.emplace_back(static_cast<std::uint32_t>(y), h);
    }
  }
  std::sort(sol_.rows.begin(), sol_.rows.end(), [](const StrategyRow& a, const StrategyRow& b) {
    if (a.state != b.state) return a.state < b.state;
    if (a.q != b.q) return a.q < b.q;
    return a.h < b.h;
  });
}

void GameBuilder::spoil() {
  const int k = opts_.human_moves;
  StateId v = sol_.start_state;
  std::uint32_t q = sol_.start_q;
  int h = k;
  double total = 0;
  std::vector<HumanEdge> hedges;
  bool budget_noted = false;
  auto push = [&](PlayStep s) { sol_.spoil.push_back(std::move(s)); };
  for (int steps = 0; steps < opts_.max_spoil_steps; ++steps) {
    if (accepting(q)) {
      PlayStep s;
      s.kind = PlayStep::Kind::Accepted;
      s.state = v;
      s.q = q;
      s.h = h;
      s.total = total;
      s.text = "task complete in " + abs_.state_name(v) + ", total cost " + format_value(total);
      push(std::move(s));
      break;
    }
    // The human's turn. With a finite value: the option of largest value, passing on ties
    // (fewest moves). With an infinite value: the human needs j0 more moves to block (the
    // least j with H_j infinite here); it passes while the robot is hopeless even so
    // (R_j0 infinite), and otherwise makes a move after which j0 - 1 moves still block. So
    // the play shows exactly the moves the block needs, no filler.
    const double pass = sol_.robot_value(v, q, h);
    const double here = sol_.human_value(v, q, h);
    HumanEdge best_move;
    bool moved = false;
    if (h > 0) {
      abs_.human_actions(v, hedges);
      if (here < kInfinity) {
        double best = pass;
        for (const HumanEdge& e : hedges) {
          const double val = sol_.human_value(e.to, sol_.step(q, e.to), h - 1);
          if (val > best) {
            best = val;
            best_move = e;
            moved = true;
          }
        }
      } else {
        int j0 = 0;
        while (j0 < h && sol_.human_value(v, q, j0) < kInfinity) ++j0;
        if (j0 > 0 && sol_.robot_value(v, q, j0) < kInfinity) {
          for (const HumanEdge& e : hedges) {
            if (sol_.human_value(e.to, sol_.step(q, e.to), j0 - 1) == kInfinity) {
              best_move = e;
              moved = true;
              break;
            }
          }
        }
      }
    }
    if (moved) {
      PlayStep s;
      s.kind = PlayStep::Kind::HumanMove;
      s.state = v;
      s.q = q;
      s.h = h;
      s.human = best_move;
      s.total = total;
      s.text = "human moves " + abs_.action_text(best_move);
      push(std::move(s));
      v = best_move.to;
      q = sol_.step(q, v);
      --h;
      continue;
    }
    // The robot: its strategy; where every action is hopeless, the most cautious choice
    // that would still work with fewer human moves left.
    std::optional<StrategyRow> row = sol_.choice(v, q, h);
    for (int j = h - 1; !row && j >= 0; --j) row = sol_.choice(v, q, j);
    if (!row) {
      PlayStep s;
      s.kind = PlayStep::Kind::Blocked;
      s.state = v;
      s.q = q;
      s.h = h;
      s.total = total;
      s.text = "blocked in " + abs_.state_name(v) + ": no sequence of robot actions reaches an accepting DFA state" +
               (h > 0 ? " against the remaining " + std::to_string(h) + " human move(s)" : "");
      push(std::move(s));
      break;
    }
    PlayStep s;
    s.kind = PlayStep::Kind::Robot;
    s.state = v;
    s.q = q;
    s.h = h;
    s.robot = row->action;
    s.cost = row->cost;
    total += row->cost;
    s.total = total;
    s.text = "robot " + abs_.action_name(row->action) + " cost " + format_value(row->cost) + " (total " + format_value(total) + ")";
    if (!budget_noted && total > opts_.budget) {
      s.text += ": budget E = " + format_value(opts_.budget) + " exceeded";
      budget_noted = true;
    }
    push(std::move(s));
    v = row->next;
    q = row->next_q;
  }
  // Reason.
  const double v0 = sol_.human_val_[0][start_];
  if (sol_.value == kInfinity) {
    if (v0 == kInfinity) {
      sol_.reason = "no sequence of robot actions can reach an accepting DFA state from the initial state " +
                    abs_.state_name(sol_.start_state) + ", even without human moves";
    } else {
      int need = 1;
      while (need <= k && sol_.human_val_[need][start_] < kInfinity) ++need;
      sol_.reason = "the human can block the task with " + std::to_string(need) + " move(s) (k = " +
                    std::to_string(k) + "); without human moves it would cost " + format_value(v0);
    }
  } else {
    sol_.reason = "the human can force cost " + format_value(sol_.value) + " > E = " + format_value(opts_.budget) +
                  " (without human moves: " + format_value(v0) + ")";
  }
}

std::optional<GameSolution> solve_game(const Abstraction& abs, const GameOptions& opts, Diagnostics& diags) {
  if (!abs.ok()) {
    diags.error({}, "game: the abstraction could not be built");
    return std::nullopt;
  }
  if (opts.human_moves < 0) {
    diags.error({}, "game: the human budget k must be >= 0");
    return std::nullopt;
  }
  const Dfa& dfa = abs.dfa();
  if (dfa.num_states == 0 || dfa.accepting.size() != dfa.num_states) {
    diags.error({}, "game: the task's DFA is empty");
    return std::nullopt;
  }
  GameSolution sol;
  sol.budget = opts.budget;
  sol.human_moves = opts.human_moves;
  GameBuilder b(abs, opts, sol);
  GameStats& st = sol.stats;
  st.valid_states = abs.count_valid_states();
  // DFA states a pair can be expanded with: non-accepting ones that can still accept.
  std::uint32_t live = 0;
  {
    std::vector<std::uint8_t> reach(dfa.num_states, 0);
    for (std::uint32_t q = 0; q < dfa.num_states; ++q) reach[q] = dfa.accepting[q];
    for (bool changed = true; changed;) {
      changed = false;
      for (const DfaEdge& e : dfa.edges) {
        if (reach[e.src] == 0 && reach[e.dst] != 0) {
          reach[e.src] = 1;
          changed = true;
        }
      }
    }
    for (std::uint32_t q = 0; q < dfa.num_states; ++q) live += (reach[q] != 0 && dfa.accepting[q] == 0) ? 1 : 0;
    live = std::max<std::uint32_t>(live, 1);
  }
  {
    long double est = static_cast<long double>(st.valid_states) * live * (opts.human_moves + 1) * 2;
    st.estimate = est > 1.8e19L ? UINT64_MAX : static_cast<std::uint64_t>(est);
  }
  const bool on_the_fly = opts.solver == GameOptions::Solver::OnTheFly ||
                          (opts.solver == GameOptions::Solver::Auto &&
                           (abs.symmetric() || opts.human_moves <= 1 || st.estimate > opts.max_game_nodes));
  if (on_the_fly) {
    std::optional<GameSolution> s = solve_game_on_the_fly(abs, opts, diags);
    if (s) {
      s->stats.valid_states = st.valid_states;
      s->stats.estimate = st.estimate;
    }
    return s;
  }
  if (st.estimate > opts.max_game_nodes) {
    diags.limit_error({}, "game: estimated size " + std::to_string(st.estimate) + " nodes (" + std::to_string(st.valid_states) +
                        " abstract states x " + std::to_string(live) + " live DFA states x " +
                        std::to_string(opts.human_moves + 1) + " human budgets x 2 turns) exceeds the limit of " +
                        std::to_string(opts.max_game_nodes),
                "reduce the number of objects or locations, the human budget k, or simplify the task; or raise the node limit (GameOptions::max_game_nodes, `rsc compile --max-states`)");
    return std::nullopt;
  }
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  if (!b.explore(diags)) return std::nullopt;
  const auto t1 = Clock::now();
  b.solve();
  b.extract_rows();
  if (!sol.winning) b.spoil();
  const auto t2 = Clock::now();
  st.solver = "exhaustive";
  st.explore_seconds = std::chrono::duration<double>(t1 - t0).count();
  st.solve_seconds = std::chrono::duration<double>(t2 - t1).count();
  return sol;
}

}  // namespace rsc
