// Internals of the game solvers (compiler/game/game.cpp, the exhaustive solver, and
// compiler/game/game_search.cpp, the on-the-fly solver): the priority queue of the layered
// propagation, the large-array allocator and the exhaustive builder, whose row extraction
// and spoiling play both solvers share. Not part of the stage's interface.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <unordered_map>
#include <vector>

#include "compiler/game/game.hpp"

namespace rsc {

namespace game_detail {

inline std::uint64_t mix(StateId s, std::uint32_t q) {
  std::uint64_t h = s * 0x9E3779B97F4A7C15ull ^ (static_cast<std::uint64_t>(q) + 0x632BE59BD9B4E019ull);
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return h;
}


// Allocator for the solver's large arrays (edges, per-node records): blocks of 2 MiB or
// more are 2 MiB-aligned and advised as transparent huge pages, which cuts the page faults
// of first touch (measured: they were a third of the exploration time at 5 objects /
// 7 locations). Smaller blocks come from operator new. The advice is only a hint.
template <class T>
struct BigAlloc {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{1} << 21;
  BigAlloc() = default;
  template <class U>
  BigAlloc(const BigAlloc<U>& /*other*/) {}  // NOLINT(google-explicit-constructor)
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHuge) return static_cast<T*>(::operator new(bytes));
    const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
    void* p = std::aligned_alloc(kHuge, rounded);
    if (p == nullptr) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
    ::madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) < kHuge) {
      ::operator delete(p);
    } else {
      std::free(p);
    }
  }
  template <class U>
  bool operator==(const BigAlloc<U>& /*other*/) const {
    return true;
  }
};
template <class T>
using BigVector = std::vector<T, BigAlloc<T>>;

inline constexpr std::uint16_t kNone = 0xffff;

// The priority queue of the layered propagation: pops entries in increasing
// (value, human, x) order, exactly as a binary heap on that order would, and accepts only
// values >= the last popped (true of the propagation: costs are >= 0 and max(r, M) >= r).
// A radix heap on the bit patterns of the non-negative doubles (their order is the
// numeric order); bucket 0 holds the entries whose value equals the last popped value and
// is kept as a binary heap on (human, x), so ties leave in the documented order.
class MonotoneQueue {
 public:
  struct Entry {
    std::uint64_t key;  // bit pattern of the value
    std::uint32_t x;
    std::uint8_t human;  // 0 = ROBOT node, 1 = HUMAN node
    [[nodiscard]] double value() const {
      double v;
      std::memcpy(&v, &key, sizeof v);
      return v;
    }
  };

  void reset() {
    for (auto& b : bucket_) b.clear();
    last_ = 0;
    size_ = 0;
  }
  [[nodiscard]] bool empty() const { return size_ == 0; }

  void push(double value, std::uint32_t x, std::uint8_t human) {
    std::uint64_t key;
    std::memcpy(&key, &value, sizeof key);
    key &= ~(std::uint64_t{1} << 63);  // -0.0 -> +0.0
    const Entry e{key, x, human};
    const int b = index(key);
    bucket_[static_cast<std::size_t>(b)].push_back(e);
    if (b == 0) std::push_heap(bucket_[0].begin(), bucket_[0].end(), TieLater{});
    ++size_;
  }

  Entry pop() {
    if (bucket_[0].empty()) {
      std::size_t i = 1;
      while (bucket_[i].empty()) ++i;
      std::uint64_t lo = ~std::uint64_t{0};
      for (const Entry& e : bucket_[i]) lo = std::min(lo, e.key);
      last_ = lo;
      std::vector<Entry> moving;
      moving.swap(bucket_[i]);
      for (const Entry& e : moving) bucket_[static_cast<std::size_t>(index(e.key))].push_back(e);
      moving.clear();
      bucket_[i].swap(moving);  // keep the capacity
      std::make_heap(bucket_[0].begin(), bucket_[0].end(), TieLater{});
    }
    std::pop_heap(bucket_[0].begin(), bucket_[0].end(), TieLater{});
    const Entry e = bucket_[0].back();
    bucket_[0].pop_back();
    --size_;
    return e;
  }

 private:
  struct TieLater {
    bool operator()(const Entry& a, const Entry& b) const {
      if (a.human != b.human) return a.human > b.human;
      return a.x > b.x;
    }
  };
  [[nodiscard]] int index(std::uint64_t key) const {
    const std::uint64_t d = key ^ last_;
    return d == 0 ? 0 : 64 - std::countl_zero(d);
  }
  std::array<std::vector<Entry>, 65> bucket_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};


// The distinct action costs F(v, a) of a game, by a 16-bit id: a cost is a rule's cost of the
// cost map or a primitive's (grasp, place, with or without the relaxation penalty), so a game
// has at most a few thousand of them, and an edge carries its cost's id instead of the double
// (the edges are the solvers' largest arrays; the values are the same doubles).
class CostTable {
 public:
  static constexpr std::uint32_t kMax = 0xffff;
  /// The id of `c`, added if new; kMax when the table is full (the caller refuses the game).
  std::uint32_t id(double c) {
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    if (bits == last_bits_ && !costs_.empty()) return last_id_;
    if ((costs_.size() + 1) * 2 > table_.size()) grow();
    const std::size_t mask = table_.size() - 1;
    for (std::size_t slot = hash(bits) & mask;; slot = (slot + 1) & mask) {
      const std::uint32_t e = table_[slot];
      if (e == 0) {
        if (costs_.size() >= kMax) return kMax;
        costs_.push_back(c);
        table_[slot] = static_cast<std::uint32_t>(costs_.size());
        break;
      }
      std::uint64_t b;
      std::memcpy(&b, &costs_[e - 1], sizeof b);
      if (b == bits) {
        last_bits_ = bits;
        last_id_ = e - 1;
        return e - 1;
      }
    }
    last_bits_ = bits;
    last_id_ = static_cast<std::uint32_t>(costs_.size() - 1);
    return last_id_;
  }
  [[nodiscard]] double operator[](std::uint16_t i) const { return costs_[i]; }
  [[nodiscard]] std::size_t size() const { return costs_.size(); }

 private:
  static std::uint64_t hash(std::uint64_t b) {
    b ^= b >> 33;
    b *= 0xff51afd7ed558ccdull;
    b ^= b >> 33;
    return b;
  }
  void grow() {
    table_.assign(table_.empty() ? 256 : table_.size() * 2, 0);
    const std::size_t mask = table_.size() - 1;
    for (std::size_t i = 0; i < costs_.size(); ++i) {
      std::uint64_t b;
      std::memcpy(&b, &costs_[i], sizeof b);
      std::size_t slot = hash(b) & mask;
      while (table_[slot] != 0) slot = (slot + 1) & mask;
      table_[slot] = static_cast<std::uint32_t>(i + 1);
    }
  }
  std::vector<double> costs_;
  std::vector<std::uint32_t> table_;  // id + 1, 0 = empty
  std::uint64_t last_bits_ = 0;
  std::uint32_t last_id_ = 0;
};

/// A reverse robot edge: the predecessor pair, its action's index and the action's cost id.
struct RevEdge {
  std::uint32_t pred;
  std::uint16_t action;
  std::uint16_t cost;
};

/// Per pair within the layer being solved: robot value (a candidate until settled), the
/// best human move into layer h - 1 (-inf: none; HUMAN = max(r, m)), the robot's choice and
/// the settled bits (bit 0 robot, bit 1 human).
struct LayerNode {
  double r;
  double m;
  std::uint16_t choice;
  std::uint8_t settled;
};

/// The propagation of one layer (docs/game.md): both solvers run exactly this, so their
/// values agree to the last bit. The caller has set every node's m and pushed the accepting
/// ones (r = 0, robot settled, a HUMAN entry of value 0). Returns the HUMAN nodes settled.
/// Pops in increasing (value, human, x) order; a HUMAN node relaxes its predecessors. (Its
/// time goes to cache misses on the popped node, its reverse list and the predecessors;
/// prefetching the predecessors first was measured slower: 16.8 s against 14.0 s at
/// game_scale 6/8/2/3.)
inline std::uint64_t propagate_layer(LayerNode* node, const std::uint64_t* rev_begin, const RevEdge* rev,
                                     const CostTable& costs, MonotoneQueue& pq) {
  std::uint64_t finite = 0;
  while (!pq.empty()) {
    const MonotoneQueue::Entry top = pq.pop();
    const std::uint32_t x = top.x;
    LayerNode& nx = node[x];
    if (top.human == 0) {
      if ((nx.settled & 1u) != 0 || top.value() != nx.r) continue;
      nx.settled |= 1u;
      const double hv = std::max(nx.r, nx.m);
      if (hv < kInfinity) pq.push(hv, x, 1);
      continue;
    }
    if ((nx.settled & 2u) != 0) continue;
    nx.settled |= 2u;
    ++finite;
    const double d = std::max(nx.r, nx.m);
    const std::uint64_t lo = rev_begin[x];
    const std::uint64_t hi = rev_begin[x + 1];
    for (std::uint64_t r = lo; r < hi; ++r) {
      const RevEdge& re = rev[r];
      LayerNode& ny = node[re.pred];
      if ((ny.settled & 1u) != 0) continue;
      const double cand = costs[re.cost] + d;
      if (cand < ny.r || (cand == ny.r && re.action < ny.choice)) {
        const bool improved = cand < ny.r;
        ny.r = cand;
        ny.choice = re.action;
        if (improved) pq.push(cand, re.pred, 0);
      }
    }
  }
  return finite;
}

}  // namespace game_detail

/// The on-the-fly solver (game_search.cpp); solve_game calls it for GameOptions::Solver::OnTheFly.
std::optional<GameSolution> solve_game_on_the_fly(const Abstraction& abs, const GameOptions& opts, Diagnostics& diags);

/// Builds the explored product and runs the layered propagation (friend of GameSolution).
class GameBuilder {
 public:
  GameBuilder(const Abstraction& abs, const GameOptions& opts, GameSolution& sol)
      : abs_(abs), dfa_(abs.dfa()), opts_(opts), sol_(sol) {
    sol_.abs_ = &abs;
  }

  bool explore(Diagnostics& diags);
  void solve();
  /// The strategy's rows (GameSolution::rows) and, for a losing game, the spoiling play,
  /// from the solution's values and choices; both solvers use them. `set_start` names the
  /// start pair for a solution that the on-the-fly solver filled.
  void extract_rows();
  void spoil();
  void set_start(std::uint32_t pair) { start_ = pair; }

 private:
  std::uint32_t block(std::uint64_t lp, std::uint32_t q);
  std::uint32_t pair_in(std::uint32_t b, std::uint32_t ee);
  void grow_blocks();
  void human_targets(std::uint32_t b, StateId v);
  std::uint32_t step(std::uint32_t q, std::uint64_t letter);
  [[nodiscard]] bool accepting(std::uint32_t q) const { return q < dfa_.accepting.size() && dfa_.accepting[q] != 0; }

  const Abstraction& abs_;
  const Dfa& dfa_;
  const GameOptions& opts_;
  GameSolution& sol_;
  std::vector<std::unordered_map<std::uint64_t, std::uint32_t>> step_cache_;
  // Reverse robot edges (CSR by successor): predecessor pair, action index, cost id.
  game_detail::CostTable costs_;
  game_detail::BigVector<game_detail::RevEdge> rev_;
  // After the renumbering, the pairs of block b are [block_first_[b], block_first_[b + 1]).
  std::vector<std::uint32_t> block_first_;
  game_detail::BigVector<std::uint64_t> rev_begin_;
  std::uint32_t start_ = 0;  // index of the start pair
  // Human moves per block (the same for every end-effector value of the block): target
  // block and moved object, [hb_begin_[b], hb_begin_[b] + hb_count_[b]).
  struct HumanTarget {
    std::uint32_t block;
    std::uint32_t object;
    std::int32_t target;  // location, -1 = ELSE
  };
  // Human moves do not depend on the end-effector value, except that the robot can be in the
  // way of a location (Abstraction::in_the_way, checked per pair where the moves are used).
  std::vector<std::uint64_t> hb_begin_;
  std::vector<std::uint32_t> hb_count_;
  std::vector<HumanTarget> hb_;
  static constexpr std::uint64_t kNotYet = ~std::uint64_t{0};
  std::uint64_t human_edges_ = 0;
};

}  // namespace rsc
