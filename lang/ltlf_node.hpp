// The interned node behind an rsc::Formula handle. Exposed (read-only) so that stages
// working on formulas (compiler/dfa) can walk them without a function call per access.
// Nodes are created and owned only by a FormulaManager (lang/ltlf.cpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lang/ltlf.hpp"

namespace rsc {

/// One hash-consed formula node. Immutable once interned (except the negation cache).
struct FormulaNode {
  FOp op = FOp::True;
  std::uint32_t id = 0;     ///< dense, creation order within the manager
  std::uint32_t depth = 1;  ///< 1 + the largest depth of a child
  std::string name;         ///< atom name (FOp::Atom only)
  std::vector<const FormulaNode*> kids;  ///< children; And/Or sorted by id
  mutable const FormulaNode* neg = nullptr;  ///< cached NNF negation, set by the manager
};

}  // namespace rsc
