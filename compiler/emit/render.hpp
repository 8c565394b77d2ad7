// DOT -> SVG through Graphviz's libgvc (layout engine "dot"), in memory.
#pragma once

#include <optional>
#include <string>

namespace rsc {

/// Lays out `dot` with the dot engine and renders SVG. On a DOT syntax error or a
/// Graphviz failure returns nullopt and sets `error`. Serialised internally: libgvc is
/// not thread-safe.
std::optional<std::string> render_svg(const std::string& dot, std::string* error = nullptr);

/// Quotes a string for a DOT ID ("..." with \" and \\ escaped; newlines as \n).
std::string dot_quote(const std::string& s);

}  // namespace rsc
