#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>

#include "fuzz_target.hpp"

namespace swarm::fuzz {
namespace fs = std::filesystem;

namespace {

struct Scratch {
  std::string path;
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/swarm-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error("fuzz: cannot make a scratch folder");
    path = pattern;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

const std::string& scratch_dir() {
  static Scratch s;
  return s.path;
}

std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

void provide(const std::string& source_file, const std::string& name) {
  static std::set<std::string> done;
  if (!done.insert(name).second) return;
  fs::copy_file(source_file, scratch_dir() + "/" + name, fs::copy_options::overwrite_existing);
}

}  // namespace swarm::fuzz
