// Where the programs find the project's files (scenarios, manifests, network profiles, models,
// perception and training configs): a relative name is looked for in the working directory,
// then in $SWARM_DATA_DIR, then in the installation's data folder PREFIX/share/swarm, found
// from the running program's own path (PREFIX/bin/swarm-*). Never in the source tree: a
// build tree mirrors an installation: build/share/swarm/* link to the source's deploy/*.
// The data folder's layout: scenarios/, manifests/, profiles/, models/, perception/, train/,
// fleets/ (the source tree's deploy/ has the same).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace swarm::data {

// The data folders after the working directory, in search order: $SWARM_DATA_DIR (when set
// and not empty), then <the running program's folder>/../share/swarm (when it exists).
std::vector<std::filesystem::path> search_dirs();

// `name` as a path to open: an absolute name as given; else the first of, in order,
// `beside`'s folder / name (when `beside`, the file that names it, is given), the working
// directory, the search_dirs() that holds it. A name found nowhere comes back unchanged, so
// that opening it fails with the name the user wrote.
std::string find(const std::string& name, const std::string& beside = {});

// The search for --help and errors: "the working directory, $SWARM_DATA_DIR (unset), then
// /usr/share/swarm".
std::string search_text();

}  // namespace swarm::data
