// Writes the sample strategy table (sample_game.hpp) to the file named on the command line;
// used by the installed-controller test and to seed the .rstrat fuzzer's corpus.
//   rsc_runtime_sample OUT.rstrat            the whole file
//   rsc_runtime_sample --payload OUT         the payload only (without the 24-byte header)
#include <cstdio>
#include <cstring>

#include "sample_game.hpp"

int main(int argc, char** argv) {
  const bool payload = argc == 3 && std::strcmp(argv[1], "--payload") == 0;
  if (argc != 2 && !payload) {
    std::fprintf(stderr, "usage: %s [--payload] OUT\n", argv[0]);
    return 2;
  }
  std::string bytes = rsc::rt::write_table(rsc::rt::sample::make_table());
  if (payload) bytes.erase(0, 24);
  const char* out = argv[argc - 1];
  std::FILE* f = std::fopen(out, "wb");
  if (!f || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
    std::fprintf(stderr, "cannot write %s\n", out);
    return 1;
  }
  std::fclose(f);
  return 0;
}
