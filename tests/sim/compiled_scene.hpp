// A scene compiled in memory and its strategy table, for the simulator's tests.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>

#include "compiler/driver/pipeline.hpp"
#include "compiler/emit/table.hpp"
#include "rsc/strategy_table.hpp"

namespace rsc::test {

struct CompiledScene {
  std::unique_ptr<Compiled> compiled;
  std::shared_ptr<const rt::StrategyTable> table;  ///< null if the compile failed
};

/// Compiles `path` (one thread, no SVGs, otherwise `o`) and builds its table; a failure is a
/// test failure.
inline CompiledScene compile_scene(const std::string& path, CompileOptions o = {}) {
  CompiledScene c;
  Diagnostics diags;
  SourceMap sources;
  o.threads = 1;
  o.svg = false;
  c.compiled = compile_in_memory(path, o, diags, sources);
  EXPECT_EQ(c.compiled->status, CompileResult::Status::Ok) << diags.render(sources);
  if (c.compiled->status != CompileResult::Status::Ok) return c;
  auto t = make_strategy_table(*c.compiled->scene, *c.compiled->costmap, *c.compiled->dfa, *c.compiled->solution, {}, diags);
  EXPECT_TRUE(t) << diags.render(sources);
  if (t) c.table = std::make_shared<const rt::StrategyTable>(std::move(*t));
  return c;
}

}  // namespace rsc::test
