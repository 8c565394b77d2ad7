// A small reduced ordered BDD package (no complement edges) used by the LTLf -> DFA
// translation (dfa.cpp). Variables are small integers; a lower index is nearer the root.
// Internal to rsc_dfa.
//
// Memory (docs/ltlf.md "Performance"): a node is 12 bytes in `nodes_`, plus one 4-byte slot
// of the open-addressing unique table (kept at most half full) and one 16-byte entry of the
// ITE computed table (direct-mapped and lossy, as in CUDD: a collision overwrites, so a
// result may be recomputed but is never wrong), sized to the number of nodes. About 40-60
// bytes a node in all, with the vectors' growth slack.
#pragma once

#include <cstdint>
#include <vector>

namespace rsc::bdd {

inline std::uint64_t hash3(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  std::uint64_t h = a * 0x9E3779B97F4A7C15ull;
  h ^= (static_cast<std::uint64_t>(b) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= (static_cast<std::uint64_t>(c) + 0x94D049BB133111EBull + (h << 6) + (h >> 2));
  h ^= h >> 31;
  return h;
}

/// A hash-consing table of (var, lo, hi) triples stored in a caller's node vector: open
/// addressing with linear probing over node ids; slot value 0 means empty, so id 0 is never
/// stored (it is a terminal or unused). Grows to stay at most half full.
template <class Node>
class UniqueTable {
 public:
  UniqueTable() { slots_.assign(std::size_t{1} << 10, 0); }
  void clear() { slots_.assign(std::size_t{1} << 10, 0); count_ = 0; }
  /// The id of (var, lo, hi) in `nodes`, appending it (with id `nodes.size() + offset`) if new.
  std::uint32_t find_or_add(std::vector<Node>& nodes, std::uint32_t offset, std::uint32_t var, std::uint32_t lo,
                            std::uint32_t hi) {
    std::size_t mask = slots_.size() - 1;
    std::size_t i = static_cast<std::size_t>(hash3(var, lo, hi)) & mask;
    while (true) {
      const std::uint32_t id = slots_[i];
      if (id == 0) break;
      const Node& n = nodes[id - offset];
      if (n.var == var && n.lo == lo && n.hi == hi) return id;
      i = (i + 1) & mask;
    }
    const auto id = static_cast<std::uint32_t>(nodes.size()) + offset;
    nodes.push_back({var, lo, hi});
    slots_[i] = id;
    if (++count_ * 2 > slots_.size()) grow(nodes, offset);
    return id;
  }
  [[nodiscard]] std::size_t bytes() const { return slots_.capacity() * sizeof(std::uint32_t); }

 private:
  void grow(const std::vector<Node>& nodes, std::uint32_t offset) {
    std::vector<std::uint32_t> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, 0);
    const std::size_t mask = slots_.size() - 1;
    for (std::uint32_t id : old) {
      if (id == 0) continue;
      const Node& n = nodes[id - offset];
      std::size_t i = static_cast<std::size_t>(hash3(n.var, n.lo, n.hi)) & mask;
      while (slots_[i] != 0) i = (i + 1) & mask;
      slots_[i] = id;
    }
  }
  std::vector<std::uint32_t> slots_;
  std::size_t count_ = 0;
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
    cache_.assign(std::size_t{1} << 10, CacheEntry{});
  }

  [[nodiscard]] std::size_t size() const { return nodes_.size(); }
  [[nodiscard]] const Node& node(std::uint32_t n) const { return nodes_[n]; }
  [[nodiscard]] static bool terminal(std::uint32_t n) { return n <= 1; }
  [[nodiscard]] std::uint32_t var_of(std::uint32_t n) const { return nodes_[n].var; }

  std::uint32_t mk(std::uint32_t var, std::uint32_t lo, std::uint32_t hi) {
    if (lo == hi) return lo;
    const std::uint32_t id = unique_.find_or_add(nodes_, 0, var, lo, hi);
    if (nodes_.size() > cache_.size()) grow_cache();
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
    {
      const CacheEntry& c = cache_[slot(f, g, h)];
      if (c.f == f && c.g == g && c.h == h) return c.r;
    }
    std::uint32_t v = nodes_[f].var;
    if (nodes_[g].var < v) v = nodes_[g].var;
    if (nodes_[h].var < v) v = nodes_[h].var;
    auto lo_of = [&](std::uint32_t n) { return nodes_[n].var == v ? nodes_[n].lo : n; };
    auto hi_of = [&](std::uint32_t n) { return nodes_[n].var == v ? nodes_[n].hi : n; };
    const std::uint32_t fl = lo_of(f), fh = hi_of(f), gl = lo_of(g), gh = hi_of(g), hl = lo_of(h), hh = hi_of(h);
    const std::uint32_t lo = ite(fl, gl, hl);
    const std::uint32_t hi = ite(fh, gh, hh);
    const std::uint32_t r = mk(v, lo, hi);
    cache_[slot(f, g, h)] = CacheEntry{f, g, h, r};  // the table may have grown: slot again
    return r;
  }

  std::uint32_t land(std::uint32_t a, std::uint32_t b) { return ite(a, b, kFalse); }
  std::uint32_t lor(std::uint32_t a, std::uint32_t b) { return ite(a, kTrue, b); }

  /// Bytes held by the node vector, the unique table and the computed table.
  [[nodiscard]] std::size_t bytes() const {
    return nodes_.capacity() * sizeof(Node) + unique_.bytes() + cache_.capacity() * sizeof(CacheEntry);
  }

 private:
  struct CacheEntry {
    std::uint32_t f = 0, g = 0, h = 0, r = 0;  // f = 0 (a terminal) never occurs in a real entry
  };
  [[nodiscard]] std::size_t slot(std::uint32_t f, std::uint32_t g, std::uint32_t h) const {
    return static_cast<std::size_t>(hash3(f, g, h)) & (cache_.size() - 1);
  }
  void grow_cache() {
    std::vector<CacheEntry> old;
    old.swap(cache_);
    cache_.assign(old.size() * 2, CacheEntry{});
    for (const CacheEntry& c : old) {
      if (c.f != 0) cache_[slot(c.f, c.g, c.h)] = c;
    }
  }

  std::vector<Node> nodes_;
  UniqueTable<Node> unique_;
  std::vector<CacheEntry> cache_;
};

}  // namespace rsc::bdd
