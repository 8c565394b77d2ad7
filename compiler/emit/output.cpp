#include "compiler/emit/output.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace rsc {

namespace fs = std::filesystem;

std::string safe_stem(const std::string& name) {
  std::string out;
  for (char c : name) {
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
              c == '-' || c == '.';
    out += ok ? c : '_';
  }
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  if (out.size() > 100) out.resize(100);
  if (out.empty()) out = "scene";
  return out;
}

void OutputSet::add(const std::string& file, std::string content) {
  if (file.empty() || file.find('/') != std::string::npos || file == "." || file == "..")
    throw std::invalid_argument("output name must be a plain file name: " + file);
  files_.emplace_back(file, std::move(content));
}

bool OutputSet::commit(Diagnostics& diags) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) {
    diags.error({dir_, 0, 0}, "cannot create the output directory: " + ec.message(),
                "choose another directory with -o");
    return false;
  }
  for (const auto& [name, content] : files_) {
    fs::path final_path = fs::path(dir_) / name;
    fs::path tmp = fs::path(dir_) / ("." + name + ".tmp." + std::to_string(::getpid()));
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out.write(content.data(), static_cast<std::streamsize>(content.size()));
      out.flush();
      if (!out) {
        diags.error({final_path.string(), 0, 0}, "cannot write the output file", "check free space and permissions");
        fs::remove(tmp, ec);
        return false;
      }
    }
    fs::rename(tmp, final_path, ec);
    if (ec) {
      diags.error({final_path.string(), 0, 0}, "cannot rename the output into place: " + ec.message());
      fs::remove(tmp, ec);
      return false;
    }
  }
  return true;
}

std::vector<std::string> OutputSet::paths() const {
  std::vector<std::string> out;
  for (const auto& f : files_) out.push_back((fs::path(dir_) / f.first).string());
  return out;
}

bool read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return static_cast<bool>(in) || in.eof();
}

}  // namespace rsc
