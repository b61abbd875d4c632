#include "internal/staged_directory.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "propsense/train/error.h"

namespace propsense::plant::internal {
namespace {

namespace fs = std::filesystem;

// A per-test folder under the temporary directory (process id and test name: parallel builds
// testing at once do not collide).
fs::path TestRoot() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path root = fs::temp_directory_path() / ("propsense_staged_" + std::to_string(::getpid()) +
                                                     "_" + info->name());
  fs::remove_all(root);
  fs::create_directories(root);
  return root;
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// Every entry under `dir`: relative path -> "file:<bytes>", "dir" or "link:<target>".
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> entries;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = e.path().lexically_relative(dir).string();
    if (e.is_symlink()) {
      entries[rel] = "link:" + fs::read_symlink(e.path()).string();
    } else if (e.is_directory()) {
      entries[rel] = "dir";
    } else {
      std::ifstream in(e.path(), std::ios::binary);
      std::ostringstream s;
      s << in.rdbuf();
      entries[rel] = "file:" + s.str();
    }
  }
  return entries;
}

// Names in `parent` other than the target's own: staging or old folders left behind.
std::vector<std::string> Leftovers(const fs::path& parent, const std::string& target_name) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(parent)) {
    const std::string name = e.path().filename().string();
    if (name != target_name) names.push_back(name);
  }
  return names;
}

fs::path OldFolder(const fs::path& root) {
  const fs::path out = root / "out";
  Write(out / "a.csv", "old a\n");
  Write(out / "ships" / "ferry.json", "{\"ship\": 1}\n");
  Write(out / "manoeuvres" / "old_trial.csv", "old trial\n");
  fs::create_directories(out / "empty");
  fs::create_symlink("a.csv", out / "link_to_a");
  return out;
}

TEST(StagedDirectory, CommitReplacesWrittenFilesAndCarriesTheOthersOver) {
  const fs::path root = TestRoot();
  const fs::path out = OldFolder(root);
  struct stat before {};
  ASSERT_EQ(::stat((out / "ships" / "ferry.json").c_str(), &before), 0);
  {
    StagedDirectory staged(out.string());
    EXPECT_EQ(staged.target(), out);
    EXPECT_EQ(staged.staging().parent_path(), root);
    staged.WriteFile("a.csv", "new a\n");
    staged.WriteFile("manoeuvres/step.csv", "new step\n");
    // Nothing visible in the target before the swap.
    EXPECT_EQ(Snapshot(out).at("a.csv"), "file:old a\n");
    EXPECT_FALSE(fs::exists(out / "manoeuvres" / "step.csv"));
    staged.KeepOthers();
    staged.Commit();
  }
  const std::map<std::string, std::string> expected = {
      {"a.csv", "file:new a\n"},
      {"empty", "dir"},
      {"link_to_a", "link:a.csv"},
      {"manoeuvres", "dir"},
      {"manoeuvres/old_trial.csv", "file:old trial\n"},
      {"manoeuvres/step.csv", "file:new step\n"},
      {"ships", "dir"},
      {"ships/ferry.json", "file:{\"ship\": 1}\n"}};
  EXPECT_EQ(Snapshot(out), expected);
  // A carried-over file is the same file (a hard link), not a copy.
  struct stat after {};
  ASSERT_EQ(::stat((out / "ships" / "ferry.json").c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);
  EXPECT_TRUE(Leftovers(root, "out").empty());
  fs::remove_all(root);
}

TEST(StagedDirectory, AnErrorBeforeCommitLeavesTheOldFolderByteIdenticalAndNoStaging) {
  const fs::path root = TestRoot();
  const fs::path out = OldFolder(root);
  const auto before = Snapshot(out);
  try {
    StagedDirectory staged(out.string());
    staged.WriteFile("a.csv", "new a\n");
    staged.WriteFile("manoeuvres/step.csv", "new step\n");
    staged.KeepOthers();
    throw RunError("injected failure before the swap");
  } catch (const RunError&) {
  }
  EXPECT_EQ(Snapshot(out), before);
  EXPECT_TRUE(Leftovers(root, "out").empty());
  fs::remove_all(root);
}

TEST(StagedDirectory, ANewFolderIsCreatedWithItsParents) {
  const fs::path root = TestRoot();
  const fs::path out = root / "deeper" / "out";
  {
    StagedDirectory staged(out.string() + "/");  // a trailing slash names the same folder
    staged.WriteFile("x.csv", "x\n");
    staged.KeepOthers();
    staged.Commit();
  }
  EXPECT_EQ(Snapshot(out), (std::map<std::string, std::string>{{"x.csv", "file:x\n"}}));
  EXPECT_TRUE(Leftovers(root / "deeper", "out").empty());
  fs::remove_all(root);
}

TEST(StagedDirectory, ATargetThatIsAFileIsAnInputErrorAndStaysUntouched) {
  const fs::path root = TestRoot();
  Write(root / "file", "keep\n");
  EXPECT_THROW(StagedDirectory((root / "file").string()), InputError);
  EXPECT_EQ(Snapshot(root), (std::map<std::string, std::string>{{"file", "file:keep\n"}}));
  fs::remove_all(root);
}

TEST(StagedDirectory, ASymbolicLinkToAFolderKeepsPointingAtTheReplacedFolder) {
  const fs::path root = TestRoot();
  const fs::path out = OldFolder(root);
  fs::create_directory_symlink("out", root / "alias");
  {
    StagedDirectory staged((root / "alias").string());
    EXPECT_EQ(staged.target(), out);
    staged.WriteFile("a.csv", "new a\n");
    staged.KeepOthers();
    staged.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(root / "alias"));
  EXPECT_EQ(Snapshot(root / "alias").at("a.csv"), "file:new a\n");
  EXPECT_EQ(Snapshot(out).at("ships/ferry.json"), "file:{\"ship\": 1}\n");
  fs::remove_all(root);
}

TEST(StagedDirectory, PathsOutsideTheFolderAreRefused) {
  const fs::path root = TestRoot();
  StagedDirectory staged((root / "out").string());
  EXPECT_THROW(staged.WriteFile("../escape.csv", "x"), RunError);
  EXPECT_THROW(staged.WriteFile("/tmp/escape.csv", "x"), RunError);
  EXPECT_FALSE(fs::exists(root / "escape.csv"));
}

// SIGTERM while files are staged (a child process, so the signal's default action can end it):
// the handler removes the staging folder and the process still ends by the signal.
TEST(StagedDirectory, SigtermWhileStagingRemovesTheStagingFolderAndKeepsTheOld) {
  const fs::path root = TestRoot();
  const fs::path out = OldFolder(root);
  const auto before = Snapshot(out);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    StagedDirectory staged(out.string());
    staged.WriteFile("a.csv", "new a\n");
    staged.WriteFile("manoeuvres/step.csv", "new step\n");
    staged.KeepOthers();
    std::raise(SIGTERM);
    ::_exit(3);  // not reached: the signal ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(Snapshot(out), before);
  EXPECT_TRUE(Leftovers(root, "out").empty());
  fs::remove_all(root);
}

// A signal held back through Commit and delivered after it, while the handler is still installed:
// the staged entries are the target now, the handler must remove none of them.
TEST(StagedDirectory, SigtermDeliveredAfterCommitRemovesNothingOfTheNewFolder) {
  const fs::path root = TestRoot();
  const fs::path out = OldFolder(root);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    StagedDirectory staged(out.string());
    staged.WriteFile("a.csv", "new a\n");
    staged.KeepOthers();
    // Raised while blocked, delivered at the unblock after Commit.
    sigset_t term;
    sigemptyset(&term);
    sigaddset(&term, SIGTERM);
    ::pthread_sigmask(SIG_BLOCK, &term, nullptr);
    std::raise(SIGTERM);
    staged.Commit();
    ::pthread_sigmask(SIG_UNBLOCK, &term, nullptr);
    ::_exit(3);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit status " << status;
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(Snapshot(out).at("a.csv"), "file:new a\n");
  EXPECT_EQ(Snapshot(out).at("ships/ferry.json"), "file:{\"ship\": 1}\n");
  EXPECT_TRUE(Leftovers(root, "out").empty());
  fs::remove_all(root);
}

}  // namespace
}  // namespace propsense::plant::internal
