// A small reduced ordered BDD package (no complement edges) used by the LTLf -> DFA
// translation (dfa.cpp). Variables are small integers; a lower index is nearer the root.
// Internal to rsc_dfa.
#pragma once

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

namespace rsc::bdd {

/// Key of a node or of an ITE triple.
struct Triple {
  std::uint32_t a = 0, b = 0, c = 0;
  friend bool operator==(const Triple&, const Triple&) = default;
};
struct TripleHash {
  std::size_t operator()(const Triple& t) const noexcept {
    std::uint64_t h = t.a * 0x9E3779B97F4A7C15ull;
    h ^= (static_cast<std::uint64_t>(t.b) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= (static_cast<std::uint64_t>(t.c) + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
    h ^= h >> 31;
    return static_cast<std::size_t>(h);
  }
};

/// Node ids: 0 = false, 1 = true, then internal nodes in creation order.
class Manager {
 public:
  static constexpr std::uint32_t kFalse = 0;
  static constexpr std::uint32_t kTrue = 1;
  static constexpr std::uint32_t kTerminalVar = 0xFFFFFFFFu;

  struct Node {
    std::uint32_t var, lo, hi;
  };

  Manager() {
    nodes_.push_back({kTerminalVar, 0, 0});
    nodes_.push_back({kTerminalVar, 1, 1});
  }

  [[nodiscard]] std::size_t size() const { return nodes_.size(); }
  [[nodiscard]] const Node& node(std::uint32_t n) const { return nodes_[n]; }
  [[nodiscard]] static bool terminal(std::uint32_t n) { return n <= 1; }
  [[nodiscard]] std::uint32_t var_of(std::uint32_t n) const { return nodes_[n].var; }

  std::uint32_t mk(std::uint32_t var, std::uint32_t lo, std::uint32_t hi) {
    if (lo == hi) return lo;
    Triple k{var, lo, hi};
    auto it = unique_.find(k);
    if (it != unique_.end()) return it->second;
    auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({var, lo, hi});
    unique_.emplace(k, id);
    return id;
  }

  std::uint32_t var(std::uint32_t v) { return mk(v, kFalse, kTrue); }
  std::uint32_t nvar(std::uint32_t v) { return mk(v, kTrue, kFalse); }

  std::uint32_t ite(std::uint32_t f, std::uint32_t g, std::uint32_t h) {
    if (f == kTrue) return g;
    if (f == kFalse) return h;
    if (g == h) return g;
    if (g == kTrue && h == kFalse) return f;
    if (g == f) g = kTrue;   // ite(f, f, h) = ite(f, 1, h)
    if (h == f) h = kFalse;  // ite(f, g, f) = ite(f, g, 0)
    if (g == h) return g;
    Triple k{f, g, h};
    auto it = ite_cache_.find(k);
    if (it != ite_cache_.end()) return it->second;
    std::uint32_t v = nodes_[f].var;
    if (nodes_[g].var < v) v = nodes_[g].var;
    if (nodes_[h].var < v) v = nodes_[h].var;
    auto lo_of = [&](std::uint32_t n) { return nodes_[n].var == v ? nodes_[n].lo : n; };
    auto hi_of = [&](std::uint32_t n) { return nodes_[n].var == v ? nodes_[n].hi : n; };
    const std::uint32_t fl = lo_of(f), fh = hi_of(f), gl = lo_of(g), gh = hi_of(g), hl = lo_of(h), hh = hi_of(h);
    std::uint32_t lo = ite(fl, gl, hl);
    std::uint32_t hi = ite(fh, gh, hh);
    std::uint32_t r = mk(v, lo, hi);
    ite_cache_.emplace(k, r);
    return r;
  }

  std::uint32_t land(std::uint32_t a, std::uint32_t b) { return ite(a, b, kFalse); }
  std::uint32_t lor(std::uint32_t a, std::uint32_t b) { return ite(a, kTrue, b); }

 private:
  std::vector<Node> nodes_;
  std::unordered_map<Triple, std::uint32_t, TripleHash> unique_;
  std::unordered_map<Triple, std::uint32_t, TripleHash> ite_cache_;
};

}  // namespace rsc::bdd
