// rsc explain: the strategy in readable terms: what the robot does and how it answers every
// human move, to a depth. From a scene, the solved game's explanation; from a .rstrat, the
// same tree rebuilt from the table's rows through the runtime (what a controller would do).
#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <tuple>
#include <filesystem>
#include <iostream>

#include "compiler/driver/pipeline.hpp"
#include "compiler/game/game.hpp"
#include "compiler/game/game_emit.hpp"
#include "rsc/executive.hpp"
#include "rsc/rules.hpp"
#include "rsc/strategy_table.hpp"
#include "tool/commands.hpp"

namespace rsc::tool {

namespace {

// The strategy tree of a table, as the runtime sees it: at every robot turn the row of
// (state, q, h), and for h > 0 the answer to every human move (the runtime's rules,
// rsc/rules.hpp, supported_by included) the table has a row for.
// Values are recomputed from the rows: R(x, h) is the row's value, the human value
// H(x, h) = max(R(x, h), max over moves of H(move(x), h - 1)) (DESIGN.md "The game").
class TableExplainer {
 public:
  explicit TableExplainer(std::shared_ptr<const rt::StrategyTable> t) : t_(std::move(t)), ex_(t_) {}

  std::string run(int depth) {
    ex_.reset();
    const rt::StrategyTable& t = *t_;
    out_ << "value E_p = " << format_value(t.value) << ", budget E = " << format_value(t.budget)
         << ", human moves k = " << t.human_moves << ": " << (t.winning ? "winning" : "NOT winning") << "\n";
    out_ << "start: " << rt::state_name(t, ex_.state()) << " (q = " << ex_.dfa_state() << ")\n";
    human(ex_.state(), ex_.dfa_state(), t.human_moves, depth, 1);
    if (truncated_) out_ << "... (truncated after " << kMaxLines << " lines; lower the depth)\n";
    if (skipped_ > 0) {
      out_ << "(" << skipped_ << " human move(s) with no row in the table left out: moves the compiled game does not"
           << " allow, e.g. onto a location whose supports are empty)\n";
    }
    return out_.str();
  }

 private:
  static constexpr int kMaxLines = 5000;  // as the scene explainer

  // The table-level rules are the runtime's (rsc/rules.hpp): human moves, rows, values.
  [[nodiscard]] bool accepting(std::uint32_t q) const { return values_.accepting(q); }
  [[nodiscard]] const rt::Row* row(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h) const {
    const int s = ex_.state_index(v);
    return s < 0 ? nullptr : rt::find_row(*t_, static_cast<std::uint32_t>(s), q, h);
  }
  struct Move {
    std::uint32_t object;
    std::uint32_t target;  // location, or L for Else
    rt::AbstractState to;
    std::uint32_t q;
  };
  [[nodiscard]] std::vector<Move> moves(const rt::AbstractState& v, std::uint32_t q) const {
    std::vector<Move> out;
    for (rt::HumanMove& m : rt::human_moves(*t_, v)) {
      const std::uint32_t q2 = ex_.step(q, ex_.letter(m.to));
      out.push_back({m.object, m.target, std::move(m.to), q2});
    }
    return out;
  }
  [[nodiscard]] bool known(const Move& m) const { return values_.known(m.to, m.q); }
  double human_value(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h) { return values_.human(v, q, h); }
  void line(int indent, const std::string& text) {
    if (lines_ >= kMaxLines) {
      truncated_ = true;
      return;
    }
    ++lines_;
    out_ << std::string(static_cast<std::size_t>(indent) * 2, ' ') << text << "\n";
  }
  void human(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h, int depth, int indent) {
    if (truncated_) return;
    if (accepting(q)) {
      line(indent, "task complete");
      return;
    }
    if (depth <= 0) {
      line(indent, "... (value " + format_value(human_value(v, q, h)) + ")");
      return;
    }
    if (h == 0) {
      robot(v, q, h, depth, indent);
      return;
    }
    line(indent, "if the human does nothing:");
    robot(v, q, h, depth, indent + 1);
    for (const Move& m : moves(v, q)) {
      if (!known(m)) {
        ++skipped_;
        continue;
      }
      const std::string target = m.target < t_->locations.size() ? t_->locations[m.target] : std::string("else");
      line(indent, "if the human moves " + t_->objects[m.object] + " to " + target + " (then at most " +
                       format_value(human_value(m.to, m.q, h - 1)) + " to finish):");
      human(m.to, m.q, h - 1, depth, indent + 1);
    }
  }
  void robot(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h, int depth, int indent) {
    if (truncated_) return;
    const rt::Row* r = row(v, q, h);
    if (r == nullptr) {
      line(indent, "no row for " + rt::state_name(*t_, v) + " (q = " + std::to_string(q) + ", h = " + std::to_string(h) +
                       "): the strategy guarantees nothing here");
      return;
    }
    const std::optional<rt::AbstractState> next = ex_.apply(v, r->action);
    if (!next) {
      line(indent, "row action " + rt::action_name(*t_, r->action) + " is not enabled in " + rt::state_name(*t_, v));
      return;
    }
    line(indent, "robot " + rt::action_name(*t_, r->action) + ", cost " + format_value(r->cost) + " (at most " +
                     format_value(r->value) + " from here) -> " + rt::state_name(*t_, *next));
    human(*next, ex_.step(q, ex_.letter(*next)), h, depth - 1, indent + 1);
  }

  std::shared_ptr<const rt::StrategyTable> t_;
  rt::Executive ex_;
  rt::Values values_{ex_};
  std::ostringstream out_;
  int lines_ = 0;
  bool truncated_ = false;
  std::size_t skipped_ = 0;
};

int explain_table(const std::string& path, int depth) {
  rt::LoadResult lr = rt::load_table_file(path);
  if (!lr.ok()) {
    std::fprintf(stderr, "%s: error: strategy table refused (%s): %s\n", path.c_str(), rt::to_string(lr.error),
                 lr.message.c_str());
    return 6;
  }
  auto table = std::make_shared<const rt::StrategyTable>(std::move(lr.table));
  std::cout << rt::describe_table(*table) << "\n";
  TableExplainer ex(table);
  std::cout << ex.run(depth);
  return table->winning ? 0 : 3;
}

}  // namespace

int cmd_explain(const ExplainArgs& args) {
  if (std::filesystem::path(args.input).extension() == ".rstrat") return explain_table(args.input, args.depth);
  Diagnostics diags;
  SourceMap sources;
  CompileOptions opts;
  std::unique_ptr<Compiled> c = compile_in_memory(args.input, opts, diags, sources);
  diags.sort();
  std::fputs(diags.render(sources).c_str(), stderr);
  if (!c->solution) return c->status == CompileResult::Status::ResourceLimit ? 4 : 1;
  std::cout << explain_strategy(*c->solution, args.depth);
  return c->solution->winning ? 0 : 3;
}

}  // namespace rsc::tool
