// An upper bound of how deeply the collections of a YAML text nest, computed by a small
// lexer without recursion. yaml-cpp parses recursively (one stack frame chain per level),
// so the scene loader refuses absurdly deep input with this bound before yaml-cpp sees it.
#pragma once

#include <string_view>

namespace rsc {

/// Result of scan_yaml_depth.
struct YamlDepth {
  int depth = 0;  ///< estimated maximum nesting depth (>= the real one)
  int line = 0;   ///< 1-based place where `limit` was first exceeded; 0 if it was not
  int col = 0;
};

/// Estimates the maximum nesting depth of block and flow collections in `text`. The lexer
/// follows YAML's rules for quotes, comments, flow indicators, block scalars and plain
/// multi-line scalars closely enough that the estimate is never below the depth yaml-cpp
/// reaches (tests/fuzz/fuzz_scene checks this against yaml-cpp's own events); it may be
/// above it (e.g. a `[` inside a plain scalar counts as an opening).
[[nodiscard]] YamlDepth scan_yaml_depth(std::string_view text, int limit);

}  // namespace rsc
