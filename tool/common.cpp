#include "tool/common.hpp"

#include <cstdio>

namespace rsc::tool {

void print_diags(Diagnostics& diags, const SourceMap& sources) {
  diags.sort();
  const std::string text = diags.render(sources);
  if (!text.empty()) std::fputs(text.c_str(), stderr);
  const std::size_t errors = diags.error_count();
  if (errors > 0) std::fprintf(stderr, "%zu error%s\n", errors, errors == 1 ? "" : "s");
}

Exit exit_for(CompileResult::Status status) {
  switch (status) {
    case CompileResult::Status::Ok: return Exit::Ok;
    case CompileResult::Status::InputError: return Exit::Input;
    case CompileResult::Status::NotWinning: return Exit::NotWinning;
    case CompileResult::Status::ResourceLimit: return Exit::Resource;
    case CompileResult::Status::OutputError: return Exit::Output;
  }
  return Exit::Internal;
}

std::shared_ptr<const rt::StrategyTable> load_table(const std::string& path, Exit& exit) {
  rt::LoadResult lr = rt::load_table_file(path);
  if (lr.ok()) {
    exit = Exit::Ok;
    return std::make_shared<const rt::StrategyTable>(std::move(lr.table));
  }
  if (lr.error == rt::LoadError::Io) {
    std::fprintf(stderr, "%s: error: cannot read the strategy table: %s\n", path.c_str(), lr.message.c_str());
    exit = Exit::Input;
    return nullptr;
  }
  std::fprintf(stderr, "%s: error: strategy table refused (%s): %s\n", path.c_str(), rt::to_string(lr.error),
               lr.message.c_str());
  std::fprintf(stderr, "  hint: recompile the scene with `rsc compile`; never run a table the loader refused\n");
  exit = Exit::BadTable;
  return nullptr;
}

}  // namespace rsc::tool
