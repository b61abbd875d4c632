#include "propsense/train/atomic_file.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "propsense/train/error.h"

namespace propsense {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("propsense_atomic_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const { std::ofstream(Path(name)) << text; }
  std::string ReadError(const std::string& path, std::uint64_t limit = 1 << 20) const {
    try {
      ReadFileToString(path, limit);
    } catch (const InputError& e) {
      return e.what();
    }
    return "(read)";
  }
  bool NoTemporaries() const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
    }
    return true;
  }
  fs::path dir_;
};

TEST_F(Files, ReadsRegularFilesOnlyWithoutBlocking) {
  Write("a.txt", "hello");
  EXPECT_EQ(ReadFileToString(Path("a.txt")), "hello");
  EXPECT_EQ(ReadError("/dev/zero"), "/dev/zero: is a character device, expected a regular file");
  EXPECT_EQ(ReadError(dir_.string()), dir_.string() + ": is a directory, expected a regular file");
  ASSERT_EQ(::mkfifo(Path("p").c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ReadError(Path("p")), Path("p") + ": is a FIFO (named pipe), expected a regular file");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_NE(ReadError(Path("missing")).find("cannot open file for reading"), std::string::npos);
}

TEST_F(Files, SizeLimitIsStatedAndConfigurable) {
  Write("a.txt", std::string(100, 'x'));
  EXPECT_EQ(ReadFileToString(Path("a.txt"), 100).size(), 100u);
  EXPECT_EQ(ReadError(Path("a.txt"), 99),
            Path("a.txt") + ": file of 100 bytes exceeds the input limit of 99 bytes "
                            "(PROPSENSE_MAX_INPUT_BYTES sets it)");
  ::setenv("PROPSENSE_MAX_INPUT_BYTES", "12", 1);
  EXPECT_EQ(InputFileLimitBytes(), 12u);
  EXPECT_THROW(ReadFileToString(Path("a.txt")), InputError);
  ::setenv("PROPSENSE_MAX_INPUT_BYTES", "12k", 1);
  EXPECT_THROW(InputFileLimitBytes(), InputError);
  ::unsetenv("PROPSENSE_MAX_INPUT_BYTES");
  EXPECT_EQ(InputFileLimitBytes(), std::uint64_t{1} << 30);
}

// The outputs of one command: nothing renamed until all are staged; an error on the way (here
// an unwritable folder for the second) leaves the first target untouched and no temporary.
TEST_F(Files, OutputSetIsAllOrNothing) {
  Write("model.json", "old");
  {
    OutputFiles set;
    set.Stage(Path("model.json"), "new");
    EXPECT_THROW(set.Stage(Path("missing/record.csv"), "r"), RunError);
  }
  std::ifstream in(Path("model.json"));
  std::string text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_TRUE(NoTemporaries());
  OutputFiles set;
  set.Stage(Path("model.json"), "new");
  set.Stage(Path("record.csv"), "r");
  set.Commit();
  EXPECT_EQ(ReadFileToString(Path("model.json")), "new");
  EXPECT_EQ(ReadFileToString(Path("record.csv")), "r");
  EXPECT_TRUE(NoTemporaries());
}

// A rename that fails part-way through the set (the second target is a non-empty folder, which
// rename(2) cannot replace) puts the first target back: its old content, no new file created,
// no temporary or backup left, and the message names the failing file and the rollback.
TEST_F(Files, OutputSetRollsBackWhenALaterRenameFails) {
  Write("model.json", "old");
  fs::create_directories(dir_ / "record.csv" / "inside");
  OutputFiles set;
  set.Stage(Path("model.json"), "new");
  set.Stage(Path("new.txt"), "created");
  set.Stage(Path("record.csv"), "r");
  std::string message;
  try {
    set.Commit();
  } catch (const RunError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("record.csv"), std::string::npos) << message;
  EXPECT_NE(message.find("were put back"), std::string::npos) << message;
  EXPECT_EQ(ReadFileToString(Path("model.json")), "old");
  EXPECT_FALSE(fs::exists(dir_ / "new.txt"));
  EXPECT_TRUE(fs::is_directory(dir_ / "record.csv" / "inside"));
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    EXPECT_EQ(name.find(".bak."), std::string::npos) << name;
  }
  // A successful set leaves no backup of the replaced target.
  OutputFiles again;
  again.Stage(Path("model.json"), "newer");
  again.Commit();
  EXPECT_EQ(ReadFileToString(Path("model.json")), "newer");
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find(".bak."), std::string::npos);
  }
}

std::string CheckError(const std::vector<NamedPath>& in, const std::vector<NamedPath>& out) {
  try {
    CheckOutputPaths(in, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(Files, OutputsAreCheckedAgainstInputsAndEachOther) {
  Write("data.csv", "x\n");
  fs::create_directories(dir_ / "sub");
  fs::create_symlink(Path("data.csv"), Path("link.csv"));
  const std::string data = Path("data.csv");
  EXPECT_EQ(CheckError({{"--data", data}}, {{"--out", Path("m.json")}, {"--record", ""}}), "");
  EXPECT_EQ(CheckError({{"--data", data}}, {{"--out", data}}),
            "--out '" + data + "' is the same file as --data '" + data + "': an output would overwrite an input");
  // The same file by another name: a symbolic link, or a path through "..".
  EXPECT_NE(CheckError({{"--data", data}}, {{"--out", Path("link.csv")}}).find("same file as --data"),
            std::string::npos);
  EXPECT_NE(CheckError({{"--data", data}}, {{"--out", (dir_ / "sub" / ".." / "data.csv").string()}})
                .find("same file as --data"),
            std::string::npos);
  // Two outputs that do not exist yet, the same path.
  EXPECT_NE(CheckError({}, {{"--out", Path("m.json")}, {"--record", (dir_ / "sub/../m.json").string()}})
                .find("--record '" + (dir_ / "sub/../m.json").string() + "' is the same file as --out"),
            std::string::npos);
  EXPECT_NE(CheckError({}, {{"--out", Path("sub")}}).find("is a directory"), std::string::npos);
  EXPECT_NE(CheckError({}, {{"--out", Path("nowhere/m.json")}}).find("does not exist"), std::string::npos);
}

// SIGTERM removes the registered temporaries and ends the process by the signal.
TEST_F(Files, SignalRemovesRegisteredTemporaryFiles) {
  const std::string tmp = TemporaryPathFor(Path("out.csv"));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    InstallTemporaryFileCleanup();
    RegisterTemporaryFile(tmp);
    std::ofstream(tmp) << "half";
    ::raise(SIGTERM);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(fs::exists(tmp));
}

}  // namespace
}  // namespace propsense
