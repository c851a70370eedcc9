// The fuzz targets without libFuzzer (any compiler): runs the target on each seed file, then on
// deterministic mutations of each (bit flips, byte changes, cuts, repeats, insertions), so the
// test suite exercises every target on every build. A crash, a sanitizer report or an exception
// other than swarm::Error escaping fails it. The coverage-guided runs are the fuzz preset's.
// Usage: fuzz_NAME_replay [--mutations N] [--seed S] FILE_OR_DIR...
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "fuzz_target.hpp"

namespace {

std::vector<std::uint8_t> read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// One mutation of `seed`, chosen by `rng`.
std::vector<std::uint8_t> mutate(const std::vector<std::uint8_t>& seed, std::mt19937_64& rng) {
  auto v = seed;
  auto pick = [&](std::size_t n) { return n ? static_cast<std::size_t>(rng() % n) : 0; };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:  // flip a bit
        if (!v.empty()) v[pick(v.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:  // an interesting byte
        if (!v.empty()) {
          static const std::uint8_t kBytes[] = {0, 1, 0x7f, 0x80, 0xff, '\n', ':', '-', '[', '{', '"', '9'};
          v[pick(v.size())] = kBytes[rng() % sizeof kBytes];
        }
        break;
      case 2:  // cut the end off
        v.resize(pick(v.size() + 1));
        break;
      case 3: {  // repeat a slice
        if (v.empty()) break;
        const auto at = pick(v.size()), len = std::min<std::size_t>(pick(64) + 1, v.size() - at);
        std::vector<std::uint8_t> slice(v.begin() + static_cast<std::ptrdiff_t>(at),
                                        v.begin() + static_cast<std::ptrdiff_t>(at + len));
        v.insert(v.begin() + static_cast<std::ptrdiff_t>(pick(v.size() + 1)), slice.begin(), slice.end());
        break;
      }
      case 4:  // random bytes in
        for (int i = 0, n = 1 + static_cast<int>(rng() % 8); i < n; ++i)
          v.insert(v.begin() + static_cast<std::ptrdiff_t>(pick(v.size() + 1)), static_cast<std::uint8_t>(rng()));
        break;
      default:  // a large little-endian integer over 4 or 8 bytes (lengths, counts)
        if (v.size() >= 8) {
          const auto at = pick(v.size() - 7);
          const std::uint64_t big = rng() % 2 ? 0xffffffffffffffffull : 0x7fffffffull;
          std::memcpy(v.data() + at, &big, rng() % 2 ? 8 : 4);
        }
        break;
    }
  }
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 200;
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutations" && i + 1 < argc) {
      mutations = std::atol(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: %s [--mutations N] [--seed S] FILE_OR_DIR...\n", argv[0]);
      return 0;
    } else if (std::filesystem::is_directory(a)) {
      for (const auto& e : std::filesystem::recursive_directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(a)) {
      files.push_back(a);
    } else {
      std::fprintf(stderr, "%s: no such file or folder: %s\n", argv[0], a.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "%s: no seed files\n", argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  std::mt19937_64 rng(seed);
  long runs = 0;
  for (const auto& f : files) {
    const auto bytes = read_file(f);
    LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    ++runs;
    for (long m = 0; m < mutations; ++m, ++runs) {
      const auto v = mutate(bytes, rng);
      LLVMFuzzerTestOneInput(v.data(), v.size());
    }
  }
  std::printf("%s: %zu seeds, %ld runs, no crash\n", argv[0], files.size(), runs);
  return 0;
}
