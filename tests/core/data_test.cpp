// Where the programs find their files (swarm/core/data.hpp): beside the file that names it,
// the working directory, $SWARM_DATA_DIR, the installation's data folder (here the build
// tree's, build/share/swarm, beside build/bin where this test runs); a name found nowhere
// comes back as written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "support/temp_files.hpp"
#include "swarm/core/data.hpp"

namespace swarm::data {
namespace {

namespace fs = std::filesystem;

void touch(const fs::path& p) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << "x\n";
}

// Runs the test in `dir` with SWARM_DATA_DIR as given (unset if empty), then restores both.
class Data : public ::testing::Test {
 protected:
  void SetUp() override {
    old_cwd_ = fs::current_path();
    fs::current_path(cwd_.path());
    if (const char* e = std::getenv("SWARM_DATA_DIR")) old_env_ = e;
    unsetenv("SWARM_DATA_DIR");
  }
  void TearDown() override {
    fs::current_path(old_cwd_);
    if (old_env_.empty()) unsetenv("SWARM_DATA_DIR");
    else setenv("SWARM_DATA_DIR", old_env_.c_str(), 1);
  }
  test::TempDir cwd_, env_, beside_;
  fs::path old_cwd_;
  std::string old_env_;
};

TEST_F(Data, TheInstallationsFolderIsFoundFromTheProgramsPath) {
  // build/bin/data_test -> build/share/swarm, which links to the source's deploy/ folders.
  const auto found = find("scenarios/paper-3v3.yaml");
  EXPECT_TRUE(fs::path(found).is_absolute()) << found;
  EXPECT_EQ(fs::path(found).parent_path().parent_path().filename(), "swarm");
  EXPECT_TRUE(fs::exists(found));
  ASSERT_FALSE(search_dirs().empty());
  EXPECT_EQ(search_dirs().back().filename(), "swarm");
  EXPECT_NE(search_text().find("then $SWARM_DATA_DIR (unset), then "), std::string::npos) << search_text();
}

TEST_F(Data, TheOrderIsBesideThenHereThenTheEnvironmentThenInstalled) {
  const std::string name = "scenarios/paper-3v3.yaml";
  touch(env_.path() / name);
  setenv("SWARM_DATA_DIR", env_.path().c_str(), 1);
  EXPECT_EQ(find(name), (env_.path() / name).string());  // before the installed one
  touch(cwd_.path() / name);
  EXPECT_EQ(find(name), name);  // the working directory's, as written
  touch(beside_.path() / name);
  const std::string manifest = (beside_.path() / "m.yaml").string();
  EXPECT_EQ(find(name, manifest), (beside_.path() / name).string());  // beside the file naming it
  EXPECT_NE(search_text().find(env_.path().string()), std::string::npos);
}

TEST_F(Data, ANameFoundNowhereOrAbsoluteComesBackAsWritten) {
  EXPECT_EQ(find("scenarios/no-such.yaml"), "scenarios/no-such.yaml");
  EXPECT_EQ(find("/nowhere/x.yaml"), "/nowhere/x.yaml");
  EXPECT_EQ(find(""), "");
  EXPECT_EQ(find("scenarios"), "scenarios");  // a folder is not a file
}

}  // namespace
}  // namespace swarm::data
