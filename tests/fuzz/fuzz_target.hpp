// What every fuzz target shares: the libFuzzer entry point each defines, and a scratch file
// for the loaders that read a path. A target catches swarm::Error (the clear refusal bad input
// must get) and nothing else: anything else escaping, a crash or a sanitizer report is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace swarm::fuzz {

// The process's scratch folder (made once, under $TMPDIR or /tmp, removed at exit).
const std::string& scratch_dir();
// Writes the input to scratch_dir()/name and returns the path.
std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name);
// Copies `source_file` (a path under the source tree) to scratch_dir()/name once.
void provide(const std::string& source_file, const std::string& name);

}  // namespace swarm::fuzz
