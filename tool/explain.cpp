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
#include "tool/common.hpp"

namespace rsc::tool {

namespace {

// The strategy tree of a table, as the runtime sees it: at every robot turn the row of
// (state, q, h), and for h > 0 the answer to every human move (the runtime's rules,
// rsc/rules.hpp, supported_by included) the table has a row for.
// Values are recomputed from the rows: R(x, h) is the row's value, the human value
// H(x, h) = max(R(x, h), max over moves of H(move(x), h - 1)) (docs/semantics.md "The game").
class TableExplainer {
 public:
  TableExplainer(std::shared_ptr<const rt::StrategyTable> t, const ExplainOptions& o)
      : t_(std::move(t)), ex_(t_), opts_(o) {}

  std::string run(int depth) {
    ex_.reset();
    const rt::StrategyTable& t = *t_;
    out_ << "value E_p = " << format_value(t.value) << ", budget E = " << format_value(t.budget)
         << ", human moves k = " << t.human_moves << ": " << (t.winning ? "winning" : "NOT winning") << "\n";
    if (sym_.symmetric())
      out_ << "interchangeable objects: the rows are in canonical form (docs/semantics.md \"Symmetry\"); each state below is\n"
              "looked up canonicalised and the row's action mapped back to the real objects\n";
    out_ << "start: " << name(ex_.state()) << " (q = " << ex_.dfa_state() << ")\n";
    human(ex_.state(), ex_.dfa_state(), t.human_moves, depth, 1, 0);
    if (truncated_) out_ << "... (truncated after " << kMaxLines << " lines; lower the depth)\n";
    if (skipped_ > 0) {
      out_ << "(" << skipped_ << " human move(s) with no row in the table left out: moves the compiled game does not"
           << " allow, e.g. onto a location whose supports are empty)\n";
    }
    return out_.str();
  }

 private:
  static constexpr int kMaxLines = 5000;  // as the scene explainer

  // A state as the spoiling plays name it: "w1:else w2:table_2 black:hand(top) | ee=at(w1,top)".
  [[nodiscard]] std::string name(const rt::AbstractState& v) const {
    const rt::StrategyTable& t = *t_;
    const auto L = static_cast<std::uint32_t>(t.locations.size());
    auto at = [](const std::vector<std::string>& names, std::uint32_t i) {
      return i < names.size() ? names[i] : std::to_string(i);
    };
    std::string s;
    for (std::uint32_t i = 0; i < v.loc.size(); ++i) {
      if (i > 0) s += ' ';
      const std::uint32_t l = v.loc[i];
      s += at(t.objects, i) + ":" + (l < L ? t.locations[l] : l == L ? std::string("else") : "hand(" + at(t.grasps, l - L - 1) + ")");
    }
    s += " | ee=";
    switch (v.ee.kind) {
      case rt::EeKind::Home: s += "home"; break;
      case rt::EeKind::At: s += "at(" + at(t.objects, v.ee.object) + "," + at(t.grasps, v.ee.grasp) + ")"; break;
      case rt::EeKind::Else: s += "else"; break;
      case rt::EeKind::Location: s += at(t.locations, v.ee.location); break;
      case rt::EeKind::Hover:
        s += "hover(" + (v.ee.location < L ? t.locations[v.ee.location] : std::string("else")) + "," + at(t.grasps, v.ee.grasp) + ")";
        break;
    }
    return s;
  }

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
  [[nodiscard]] double robot_value(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h) const {
    return values_.robot(v, q, h);
  }
  void line(int indent, const std::string& text) {
    if (lines_ >= kMaxLines) {
      truncated_ = true;
      return;
    }
    ++lines_;
    out_ << std::string(static_cast<std::size_t>(indent) * 2, ' ') << text << "\n";
  }
  void human(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h, int depth, int indent, int moved) {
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
      robot(v, q, h, depth, indent, moved);
      return;
    }
    if (opts_.human_depth >= 0 && moved >= opts_.human_depth) {
      line(indent, "(further human moves not shown; with them at most " + format_value(human_value(v, q, h)) + " to finish)");
      robot(v, q, h, depth, indent, moved);
      return;
    }
    std::vector<Move> shown;
    for (const Move& m : moves(v, q)) {
      if (!known(m)) {
        ++skipped_;
        continue;
      }
      if (opts_.hide_noop && m.to == v) continue;  // Else to Else with the hand elsewhere: nothing changes
      shown.push_back(m);
    }
    auto text = [&](const Move& m) {
      const std::string target = m.target < t_->locations.size() ? t_->locations[m.target] : std::string("else");
      return t_->objects[m.object] + " to " + target;
    };
    if (opts_.worst_only) {
      const double pass = robot_value(v, q, h);
      int worst = -1;
      double worst_value = pass;
      for (std::size_t i = 0; i < shown.size(); ++i) {
        const double val = human_value(shown[i].to, shown[i].q, h - 1);
        if (val > worst_value) {
          worst = static_cast<int>(i);
          worst_value = val;
        }
      }
      if (worst < 0) {
        line(indent, "the worst human does nothing:");
        robot(v, q, h, depth, indent, moved);
        return;
      }
      const Move& m = shown[static_cast<std::size_t>(worst)];
      line(indent, "the worst human moves " + text(m) + " (then at most " + format_value(worst_value) + " to finish) -> " +
                       name(m.to) + ":");
      human(m.to, m.q, h - 1, depth, indent, moved + 1);
      return;
    }
    line(indent, "if the human does nothing:");
    robot(v, q, h, depth, indent + 1, moved);
    for (const Move& m : shown) {
      line(indent, "if the human moves " + text(m) + " (then at most " + format_value(human_value(m.to, m.q, h - 1)) +
                       " to finish):");
      human(m.to, m.q, h - 1, depth, indent + 1, moved + 1);
    }
  }
  void robot(const rt::AbstractState& v, std::uint32_t q, std::uint32_t h, int depth, int indent, int moved) {
    if (truncated_) return;
    const rt::Row* r = row(v, q, h);
    if (r == nullptr) {
      line(indent, "no row for " + name(v) + " (q = " + std::to_string(q) + ", h = " + std::to_string(h) +
                       "): the strategy guarantees nothing here");
      return;
    }
    rt::Action act = r->action;  // canonical objects: back to the real ones
    if (sym_.symmetric()) {
      sym_.canonical(v, canon_, perm_);
      const auto it = std::find(perm_.begin(), perm_.end(), act.object);
      if (it != perm_.end()) act.object = static_cast<std::uint32_t>(it - perm_.begin());
    }
    const std::optional<rt::AbstractState> next = ex_.apply(v, act);
    if (!next) {
      line(indent, "row action " + rt::action_name(*t_, act) + " is not enabled in " + name(v));
      return;
    }
    line(indent, "robot " + rt::action_name(*t_, act) + ", cost " + format_value(r->cost) + " (at most " +
                     format_value(r->value) + " from here) -> " + name(*next));
    human(*next, ex_.step(q, ex_.letter(*next)), h, depth - 1, opts_.worst_only ? indent : indent + 1, moved);  // one branch: flat
  }

  std::shared_ptr<const rt::StrategyTable> t_;
  rt::Executive ex_;
  ExplainOptions opts_;
  rt::Values values_{ex_};
  rt::Symmetry sym_{*t_};
  rt::AbstractState canon_;
  std::vector<std::uint32_t> perm_;
  std::ostringstream out_;
  int lines_ = 0;
  bool truncated_ = false;
  std::size_t skipped_ = 0;
};

int explain_table(const std::string& path, const ExplainOptions& opts) {
  Exit e = Exit::Ok;
  auto table = load_table(path, e);
  if (!table) return code(e);
  std::cout << rt::describe_table(*table) << "\n";
  TableExplainer ex(table, opts);
  std::cout << ex.run(opts.depth);
  return code(table->winning ? Exit::Ok : Exit::NotWinning);
}

}  // namespace

int cmd_explain(const ExplainArgs& args) {
  ExplainOptions eo;
  eo.depth = args.depth;
  eo.worst_only = args.worst;
  eo.human_depth = args.human_depth;
  eo.hide_noop = args.hide_noop;
  if (std::filesystem::path(args.input).extension() == ".rstrat") return explain_table(args.input, eo);
  Diagnostics diags;
  SourceMap sources;
  CompileOptions opts;
  std::unique_ptr<Compiled> c = compile_in_memory(args.input, opts, diags, sources);
  print_diags(diags, sources);
  if (!c->solution) return code(exit_for(c->status));
  std::cout << explain_strategy(*c->solution, eo);
  return code(c->solution->winning ? Exit::Ok : Exit::NotWinning);
}

}  // namespace rsc::tool
