// A non-recursive YAML lexer that bounds collection nesting (lang/yaml_depth.hpp).
//
// What it must never do is under-count: miss an opening bracket, count a closing bracket
// that YAML reads as text, or skip a line that holds structure. So it tracks the lexical
// state YAML itself uses to tell structure from text: quotes (which may span lines, with
// `\` escapes in double and `''` in single quotes), comments (`#` after white space),
// whether the next character starts a token (only then does a quote open a quoted scalar
// or `|`/`>` a block scalar), block scalars (lines indented deeper than their parent are
// text), multi-line plain scalars, and document markers. Ambiguous cases count more.
#include "lang/yaml_depth.hpp"

#include <vector>

namespace rsc {

namespace {

// yaml-cpp's white space is space and tab; a carriage return is a line break only before
// a line feed (stripped with it), elsewhere an ordinary character: `\r# x: [y]` is no
// comment (found by fuzzing).
bool blank(char c) { return c == ' ' || c == '\t'; }
// What may follow an indicator (`:`, `- `, `? `) for it to be one: white space, or 0x04,
// which yaml-cpp's stream uses as its end-of-input mark (found by fuzzing: `:\x04:`).
bool sep(char c) { return blank(c) || c == '\x04'; }

struct Level {
  long col;
  int weight;  ///< collections this indentation level can stand for
};

}  // namespace

YamlDepth scan_yaml_depth(std::string_view text, int limit) {
  YamlDepth out;
  std::vector<Level> indents;  // block levels
  int block = 0;               // sum of the weights in `indents`
  int flow = 0;                // open flow collections
  // Per open flow collection: the levels it may stand for, the levels its current entry
  // adds (`: : x` nests one map per extra `:`), and the value indicators in that entry.
  struct FlowLevel {
    int weight;
    int extra = 0;
    int colons = 0;
  };
  std::vector<FlowLevel> flow_levels;
  int flow_sum = 0;  // sum of weight + extra over `flow_levels`
  int literal = 0;             // `[`/`{` inside block plain scalars (counted to be safe)
  char quote = 0;
  bool token_start = true;     // the next non-blank character starts a token
  bool after_node = false;     // a quoted scalar or flow collection just ended (JSON-like `:`)
  bool in_property = false;    // inside an anchor or tag (`&a`, `!t`), which a blank ends
  bool plain = false;          // a block plain scalar is open and may continue
  long plain_parent = -1;      // ... on lines indented more than this
  long block_scalar_parent = -2;  // >= -1: inside a block scalar, whose lines are indented more
  long key_col = -1;           // column where the current block token began
  long line_parent = -1;       // column of the collection holding the line's first token
  bool empty_value = false;    // the last block line ended with a value indicator (`:`, `k:`)
  bool colon_last = false;     // ... the last thing on this line so far is one
  int line_no = 0;

  auto note = [&](std::size_t col) {
    const int d = block + flow_sum + literal;
    if (d > out.depth) {
      out.depth = d;
      if (d > limit && out.line == 0) {
        out.line = line_no;
        out.col = static_cast<int>(col) + 1;
      }
    }
  };
  auto push = [&](long col, int weight) {
    indents.push_back({col, weight});
    block += weight;
  };
  // Pops the levels at `col` and deeper; true if one was exactly at `col` (a sibling).
  auto pop_from = [&](long col) {
    bool same = false;
    while (!indents.empty() && indents.back().col >= col) {
      same = same || indents.back().col == col;
      block -= indents.back().weight;
      indents.pop_back();
    }
    return same;
  };

  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    if (end < text.size() && !line.empty() && line.back() == '\r') line.remove_suffix(1);  // CRLF
    ++line_no;
    const bool last_line = end == text.size();
    pos = end + 1;

    std::size_t ind = 0;
    while (ind < line.size() && (line[ind] == ' ' || line[ind] == '\t')) ++ind;
    const bool ws_only = ind >= line.size();

    if (block_scalar_parent >= -1 && quote == 0 && flow == 0) {
      if (ws_only || static_cast<long>(ind) > block_scalar_parent) {
        if (last_line) break;
        continue;  // text of the block scalar
      }
      block_scalar_parent = -2;
    }

    std::size_t i = 0;
    if (quote == 0 && flow == 0) colon_last = false;
    if (quote == 0 && flow == 0) {
      if (ws_only) {
        if (last_line) break;
        continue;
      }
      if (line[ind] == '#') {  // a comment line ends a plain scalar
        plain = false;
        if (last_line) break;
        continue;
      }
      if (ind == 0 && line[0] == '%') {  // directive
        if (last_line) break;
        continue;
      }
      const bool marker = line.size() >= 3 && (line.substr(0, 3) == "---" || line.substr(0, 3) == "...") &&
                          (line.size() == 3 || sep(line[3]));
      if (ind == 0 && marker) {
        pop_from(0);
        plain = false;
        token_start = true;
        in_property = false;
        after_node = false;
        literal = 0;
        key_col = -1;
        i = 3;
      } else if (plain && static_cast<long>(ind) > plain_parent &&
                 !(line[ind] == ':' && (ind + 1 == line.size() || sep(line[ind + 1])))) {
        token_start = false;  // continuation of a multi-line plain scalar
        i = ind;
      } else {
        plain = false;
        token_start = true;
        in_property = false;
        after_node = false;
        literal = 0;
        i = ind;
        // yaml-cpp nests a `:` (or `- `, `? `) line under the line before it when that one
        // ended with an empty value (`:` or `key:`), even at the same column: `:\n:\n:` is
        // three deep, `  :\n  :\n  - :` four (found by fuzzing). Such a line keeps the
        // level at its column and adds one.
        const bool colon_line = (line[ind] == ':' || line[ind] == '-' || line[ind] == '?') &&
                                (ind + 1 == line.size() || sep(line[ind + 1]));
        bool sibling = false;
        if (colon_line && empty_value && !indents.empty()) {
          pop_from(static_cast<long>(ind) + 1);
          if (!indents.empty() && indents.back().col == static_cast<long>(ind)) push(static_cast<long>(ind), 1), sibling = true;
        }
        if (!sibling) sibling = pop_from(static_cast<long>(ind));
        bool first = true;
        bool markers = false;
        // `- `, `? ` and `: ` (explicit entries) start nodes that may be collections; a
        // sequence may share the column of its parent key, so the first marker of a line
        // may stand for two levels.
        while (i < line.size() && (line[i] == '-' || line[i] == '?' || line[i] == ':') &&
               (i + 1 == line.size() || sep(line[i + 1]))) {
          if (indents.empty() || indents.back().col < static_cast<long>(i)) push(static_cast<long>(i), first ? 2 : 1);
          first = false;
          markers = true;
          colon_last = line[i] == ':';
          ++i;
          while (i < line.size() && blank(line[i])) ++i;
        }
        if (i < line.size() && (indents.empty() || indents.back().col < static_cast<long>(i)))
          push(static_cast<long>(i), 1);
        key_col = static_cast<long>(i);
        // A token at the column of an open collection is its entry; one deeper (or after
        // a marker) belongs to the level before it.
        line_parent = sibling && !markers ? static_cast<long>(ind)
                                          : (indents.size() >= 2 ? indents[indents.size() - 2].col : -1);
        note(ind);
      }
    }
    // Inside flow collections and quotes a line break is white space: state carries on.

    for (; i < line.size(); ++i) {
      const char c = line[i];
      if (quote == '"') {
        if (c == '\\') {
          ++i;
        } else if (c == '"') {
          quote = 0;
          after_node = true;
          token_start = false;
        }
        continue;
      }
      if (quote == '\'') {
        if (c == '\'') {
          if (i + 1 < line.size() && line[i + 1] == '\'') {
            ++i;
          } else {
            quote = 0;
            after_node = true;
            token_start = false;
          }
        }
        continue;
      }
      if (blank(c)) {
        if (in_property) {
          in_property = false;
          token_start = true;
        }
        continue;
      }
      const bool prev_blank = i == 0 || blank(line[i - 1]);
      // A comment: `#` after white space, or where a token may start or one just ended —
      // yaml-cpp skips a comment before every token, so `[#` and `]#` start one too (found
      // by fuzzing: `[# a, b]` leaves the sequence open).
      if (c == '#' && (prev_blank || token_start || after_node)) break;
      colon_last = false;
      const char next = i + 1 < line.size() ? line[i + 1] : ' ';
      if ((c == '[' || c == '{') && in_property) {  // a tag or anchor ends at a flow indicator: `!t[a]`
        in_property = false;
        token_start = true;
      }
      if (c == '[' || c == '{') {
        if (flow > 0 || token_start) {
          // An entry of a flow sequence may be a single-pair map (`[a: b]`), one more level.
          const int w = c == '[' ? 2 : 1;
          ++flow;
          flow_levels.push_back({w});
          flow_sum += w;
          token_start = true;
          after_node = false;
          plain = false;
        } else {
          ++literal;  // text in a block plain scalar; counted anyway
        }
        note(i);
        continue;
      }
      if (c == ']' || c == '}') {
        if (flow > 0) {
          --flow;
          flow_sum -= flow_levels.back().weight + flow_levels.back().extra;
          flow_levels.pop_back();
          token_start = false;
          after_node = true;
        } else if (literal > 0) {
          --literal;
        }
        continue;
      }
      if (c == ',' && flow > 0) {
        FlowLevel& f = flow_levels.back();  // the entry and the maps it opened end
        flow_sum -= f.extra;
        f.extra = 0;
        f.colons = 0;
        token_start = true;
        after_node = false;
        continue;
      }
      if (c == ':') {
        const bool flow_next = next == ',' || next == '[' || next == ']' || next == '{' || next == '}';
        if (sep(next) || (flow > 0 && (after_node || flow_next))) {
          colon_last = flow == 0;
          if (flow > 0) {
            // yaml-cpp reads a `:` where a value's node should start as the value indicator
            // of a map with an empty key, nested in that value: `[t: : : x]` is four deep
            // (found by fuzzing, across a line break: `[s, t:\n  : l1`).
            FlowLevel& f = flow_levels.back();
            if (f.colons++ > 0 && token_start) {
              ++f.extra;
              ++flow_sum;
              note(i);
            }
          }
          token_start = true;
          after_node = false;
          if (flow == 0) plain = false;  // a key ended; its value may follow
          continue;
        }
      }
      if (!token_start) {
        after_node = false;
        continue;  // inside a plain scalar (or a token's tail)
      }
      // A token starts here.
      token_start = false;
      after_node = false;
      const bool value_of_key = flow == 0 && key_col >= 0 && static_cast<long>(i) != key_col;
      if (c == '"' || c == '\'') {
        quote = c;
        plain = false;
      } else if (c == '&' || c == '!') {
        in_property = true;
      } else if (c == '*') {
        // alias: a complete node
      } else if (flow == 0 && (c == '|' || c == '>')) {
        // Block scalar: its text is on the following lines indented deeper than the
        // node that holds it (the key's column, or the entry's `-`).
        block_scalar_parent = value_of_key ? key_col : line_parent;
        break;
      } else if (flow == 0) {
        plain = true;
        plain_parent = value_of_key ? key_col : line_parent;
      }
    }
    if (quote == 0 && flow == 0) empty_value = colon_last;
    if (last_line) break;
  }
  return out;
}

}  // namespace rsc
