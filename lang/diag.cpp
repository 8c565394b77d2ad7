#include "lang/diag.hpp"

#include <algorithm>
#include <sstream>
#include <tuple>

namespace rsc {

void SourceMap::add(const std::string& file, std::string text) { texts_[file] = std::move(text); }

std::string_view SourceMap::line(const std::string& file, int line) const {
  auto it = texts_.find(file);
  if (it == texts_.end() || line <= 0) return {};
  std::string_view t = it->second;
  std::size_t pos = 0;
  for (int l = 1; l < line; ++l) {
    pos = t.find('\n', pos);
    if (pos == std::string_view::npos) return {};
    ++pos;
  }
  std::size_t end = t.find('\n', pos);
  std::string_view out = t.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  return out;
}

void Diagnostics::error(SrcLoc loc, std::string message, std::string hint) {
  items_.push_back({Severity::Error, std::move(loc), std::move(message), std::move(hint)});
}
void Diagnostics::warning(SrcLoc loc, std::string message, std::string hint) {
  items_.push_back({Severity::Warning, std::move(loc), std::move(message), std::move(hint)});
}
void Diagnostics::note(SrcLoc loc, std::string message, std::string hint) {
  items_.push_back({Severity::Note, std::move(loc), std::move(message), std::move(hint)});
}
void Diagnostics::limit_error(SrcLoc loc, std::string_view message, std::string hint) {
  items_.push_back({Severity::Error, std::move(loc), std::string(kResourceLimitPrefix) + std::string(message),
                    std::move(hint), DiagCode::ResourceLimit});
}
void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

bool Diagnostics::has_errors() const { return error_count() > 0; }

bool Diagnostics::has_error(DiagCode code) const {
  return std::any_of(items_.begin(), items_.end(),
                     [&](const Diagnostic& d) { return d.severity == Severity::Error && d.code == code; });
}

std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(std::count_if(items_.begin(), items_.end(),
                                                [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

void Diagnostics::sort() {
  std::stable_sort(items_.begin(), items_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.loc.file, a.loc.line, a.loc.col) < std::tie(b.loc.file, b.loc.line, b.loc.col);
  });
  auto same = [](const Diagnostic& a, const Diagnostic& b) {
    return a.severity == b.severity && a.loc == b.loc && a.message == b.message && a.hint == b.hint;
  };
  items_.erase(std::unique(items_.begin(), items_.end(), same), items_.end());
}

static const char* severity_name(Severity s) {
  switch (s) {
    case Severity::Error: return "error";
    case Severity::Warning: return "warning";
    case Severity::Note: return "note";
  }
  return "error";
}

std::string Diagnostics::render(const SourceMap& sources) const {
  std::ostringstream out;
  for (const Diagnostic& d : items_) {
    if (!d.loc.file.empty()) {
      out << d.loc.file;
      if (d.loc.line > 0) out << ':' << d.loc.line;
      if (d.loc.line > 0 && d.loc.col > 0) out << ':' << d.loc.col;
      out << ": ";
    }
    out << severity_name(d.severity) << ": " << d.message << '\n';
    std::string_view src = sources.line(d.loc.file, d.loc.line);
    if (!src.empty()) {
      out << "  " << src << '\n';
      if (d.loc.col > 0) {
        out << "  ";
        // Keep tabs so the caret lines up under tab-indented text.
        for (int i = 0; i + 1 < d.loc.col && static_cast<std::size_t>(i) < src.size(); ++i)
          out << (src[static_cast<std::size_t>(i)] == '\t' ? '\t' : ' ');
        out << "^\n";
      }
    }
    if (!d.hint.empty()) out << "  hint: " << d.hint << '\n';
  }
  return out.str();
}

static std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(std::string_view word, const std::vector<std::string>& candidates) {
  // Suggestions are for typos among a scene's few names; a list far beyond any limit
  // (a hostile or generated file) gets none rather than quadratic work.
  constexpr std::size_t kMaxCandidates = 4096;
  if (candidates.size() > kMaxCandidates || word.size() > 256) return {};
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const std::string& c : candidates) {
    std::size_t d = edit_distance(word, c);
    if (d < best_d || (d == best_d && c < best)) {
      best_d = d;
      best = c;
    }
  }
  std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  if (best.empty() || best_d > limit || best_d == 0) return {};
  return best;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
  std::string m = closest_match(word, candidates);
  return m.empty() ? std::string{} : "did you mean `" + m + "`?";
}

}  // namespace rsc
