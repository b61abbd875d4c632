// The hostile-input suite of issue 12: one test per failure class, each run through the built
// binary as a user would, asserting the exit code, that the message names the file and the key
// (or line), that the inputs are unchanged and that no temporary file remains.
#include <algorithm>

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "apps/run_cli.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::CliResult;
using propsense_cli_test::ReadWholeFile;
using propsense_cli_test::RunCli;

const std::string kSource = PROPSENSE_SOURCE_DIR;

class Hostile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("propsense_hostile_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // y_n = a_m - 2 b_m on 120 points, split column.
    std::ostringstream csv;
    csv << "time_s,a_m,b_m,y_n,split\n";
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 120; ++i) {
      const double a = u(rng), b = u(rng);
      csv << i << "," << a << "," << b << "," << a - 2 * b << ","
          << (i % 5 == 3 ? "validation" : i % 5 == 4 ? "test" : "train") << "\n";
    }
    Write("data.csv", csv.str());
    fs::copy_file(kSource + "/datasets/ships/ferry.json", Path("ship.json"));
    fs::copy_file(kSource + "/datasets/scenarios/speed_step_full_load.json", Path("scenario.json"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name), std::ios::binary) << text;
  }
  static std::string Replace(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }
  std::string Train(const std::string& extra = "") const {
    return "train --data " + Path("data.csv") + " --inputs a_m,b_m --outputs y_n --hidden 2 "
           "--epochs 5 --division column:split --quiet " + extra;
  }
  // Every regular file of the folder and its contents, to prove inputs unchanged.
  std::map<std::string, std::string> Snapshot() const {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.is_regular_file()) files[e.path().filename().string()] = ReadWholeFile(e.path());
    }
    return files;
  }
  // No "<name>.tmp.<pid>..." file left anywhere in the folder.
  void ExpectNoTemporaryFiles() const {
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    }
  }

  fs::path dir_;
};

// Class 1 -- a crash: thread starts that fail. With the address space limited, most of 64
// restart threads cannot get a stack; before, the half-built pool was destroyed while its threads
// ran (std::terminate, SIGABRT). Now the restarts run on the threads that started.
TEST_F(Hostile, ThreadStartFailureDoesNotAbort) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer reserves terabytes of shadow memory at start-up, which ulimit -v forbids;
  // the unit test ParallelFor.* (a starter that fails on purpose) covers this class there.
  GTEST_SKIP() << "address-space limits cannot be combined with AddressSanitizer";
#endif
  const auto before = Snapshot();
  // 1 GiB stacks within a 1.5 GiB address space: at most a thread or so can start.
  const CliResult r = RunCli(Train("--restarts 16 --threads 16 --out " + Path("m.json")),
                             "ulimit -s 1048576 && ulimit -v 1572864 &&");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.err.find("fewer threads could be started"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(Path("m.json")));
  for (const auto& [name, text] : before) EXPECT_EQ(ReadWholeFile(Path(name)), text) << name;
  ExpectNoTemporaryFiles();
}

// Class 2 -- success that cannot be read back: a column of magnitude 1e160 has a standard
// deviation that overflows; the run now fails naming the column, and no model is written.
TEST_F(Hostile, UnscalableInputRangeWritesNoModel) {
  std::string csv = "a_m,b_m,y_n,split\n";
  for (int i = 0; i < 40; ++i) {
    csv += std::to_string(i) + "e160," + std::to_string(i % 7) + "," + std::to_string(i) + "," +
           (i % 5 == 3 ? "validation" : i % 5 == 4 ? "test" : "train") + "\n";
  }
  Write("data.csv", csv);
  const auto before = Snapshot();
  const CliResult r = RunCli(Train("--out " + Path("m.json")));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("'a_m'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot be scaled"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("m.json")));
  EXPECT_EQ(Snapshot(), before);
  ExpectNoTemporaryFiles();
}

// Class 3 -- unbounded reads and work: devices, FIFOs and directories are refused at once (no
// blocking, no endless read), a file above the input limit is refused naming the limit, a 1 MB
// header of 200 000 names is checked in linear time, a scenario longer than a week is refused.
TEST_F(Hostile, UnboundedReadsAreRefused) {
  ASSERT_EQ(::mkfifo(Path("fifo.csv").c_str(), 0600), 0);
  const auto before = Snapshot();
  struct Case {
    std::string args, file, expected;
  };
  const std::vector<Case> cases = {
      {"csv check /dev/zero", "/dev/zero", "character device"},
      {"csv check " + Path("fifo.csv"), Path("fifo.csv"), "FIFO"},
      {"csv check " + dir_.string(), dir_.string(), "is a directory"},
      {"predict --model /dev/zero --data " + Path("data.csv") + " --out " + Path("p.csv"), "/dev/zero",
       "character device"},
      {"simulate --ship /dev/zero --scenario " + Path("scenario.json"), "/dev/zero", "character device"},
      {"predict --model m.json --data " + Path("fifo.csv") + " --out " + Path("p.csv"), "", "m.json"},
  };
  for (const Case& c : cases) {
    const auto start = std::chrono::steady_clock::now();
    const CliResult r = RunCli(c.args, "timeout 20");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.all();
    EXPECT_LT(seconds, 10.0) << c.args;
    if (!c.file.empty()) {
      EXPECT_NE(r.err.find(c.file + ": "), std::string::npos) << r.err;
    }
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  }
  // The size limit, configurable.
  const CliResult big = RunCli("csv check " + Path("data.csv"), "PROPSENSE_MAX_INPUT_BYTES=100");
  EXPECT_EQ(big.exit_code, 2) << big.all();
  EXPECT_NE(big.err.find(Path("data.csv") + ": file of"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("input limit of 100 bytes"), std::string::npos) << big.err;
  // 120 000 short column names (a header just under the 1 MB line limit), the last a
  // duplicate of the first: found, and fast.
  std::string header;
  for (int k = 0; k < 120000; ++k) {
    header += 'c';
    header += std::to_string(k);
    header += ',';
  }
  header += "c0\n";
  Write("wide.csv", header);
  const auto start = std::chrono::steady_clock::now();
  const CliResult wide = RunCli("csv check " + Path("wide.csv"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_EQ(wide.exit_code, 2) << wide.all();
  EXPECT_NE(wide.err.find(Path("wide.csv") + ":1: duplicate column 'c0' (columns 1 and 120001)"),
            std::string::npos)
      << wide.err.substr(0, 400);
  // A scenario of 1e9 s.
  Write("long.json", Replace(ReadWholeFile(Path("scenario.json")), "\"duration_s\": 900.0",
                             "\"duration_s\": 1e9"));
  const CliResult run = RunCli("simulate --ship " + Path("ship.json") + " --scenario " + Path("long.json"));
  EXPECT_EQ(run.exit_code, 2) << run.all();
  EXPECT_NE(run.err.find("long.json: duration_s: must be <= 604800"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("one week"), std::string::npos) << run.err;
  for (const auto& [name, text] : before) EXPECT_EQ(ReadWholeFile(Path(name)), text) << name;
  EXPECT_FALSE(fs::exists(Path("p.csv")));
  ExpectNoTemporaryFiles();
}

// Class 4 -- silent integer wrap: 4294967301 (2^32 + 5) in a ship file, a model file and on the
// command line is refused with the key and the allowed range, never read as 5.
TEST_F(Hostile, IntegersOutOfTheirTypeAreRefused) {
  const std::string ship = Replace(ReadWholeFile(Path("ship.json")),
                                   "\"cylinder_count\": {\"value\": 6,",
                                   "\"cylinder_count\": {\"value\": 4294967302,");
  Write("wrapped_ship.json", ship);
  ASSERT_EQ(RunCli(Train("--out " + Path("m.json"))).exit_code, 0);
  Write("wrapped_model.json",
        Replace(ReadWholeFile(Path("m.json")), "\"hidden_sizes\": [\n   2\n  ]",
                "\"hidden_sizes\": [\n   4294967298\n  ]"));
  const auto before = Snapshot();
  const CliResult s = RunCli("simulate --ship " + Path("wrapped_ship.json") + " --scenario " +
                             Path("scenario.json"));
  EXPECT_EQ(s.exit_code, 2) << s.all();
  EXPECT_NE(s.err.find("wrapped_ship.json: engine.cylinder_count: 4294967302 is out of range"),
            std::string::npos)
      << s.err;
  EXPECT_NE(s.err.find("[-2147483648, 2147483647]"), std::string::npos) << s.err;
  const CliResult m = RunCli("predict --model " + Path("wrapped_model.json") + " --data " +
                             Path("data.csv") + " --out " + Path("p.csv"));
  EXPECT_EQ(m.exit_code, 2) << m.all();
  EXPECT_NE(m.err.find(Path("wrapped_model.json") + ": model field 'network.hidden_sizes[0]': 4294967298 is out of range"),
            std::string::npos)
      << m.err;
  for (const std::string& arg : {std::string("--restarts 4294967297"), std::string("--seed -1"),
                                 std::string("--seed 18446744073709551616"),
                                 std::string("--epochs 99999999999")}) {
    const CliResult c = RunCli(Train(arg + " --out " + Path("x.json")));
    EXPECT_EQ(c.exit_code, 2) << arg << "\n" << c.all();
    EXPECT_NE(c.err.find(arg.substr(0, arg.find(' ')) + ": '"), std::string::npos) << c.err;
    EXPECT_NE(c.err.find("is out of range, expected an integer in ["), std::string::npos) << c.err;
  }
  // "010" is ten epochs, not octal eight.
  const CliResult ten = RunCli("train --data " + Path("data.csv") +
                               " --inputs a_m,b_m --outputs y_n --hidden 2 --division column:split "
                               "--epochs 010 --max-fail 0 --goal 0 --min-grad 0 --json --out " +
                               Path("ten.json"));
  ASSERT_EQ(ten.exit_code, 0) << ten.all();
  EXPECT_NE(ten.out.find("\"epochs\": 10,"), std::string::npos) << ten.out.substr(0, 300);
  for (const auto& [name, text] : before) EXPECT_EQ(ReadWholeFile(Path(name)), text) << name;
  EXPECT_FALSE(fs::exists(Path("x.json")));
  EXPECT_FALSE(fs::exists(Path("p.csv")));
  ExpectNoTemporaryFiles();
}

// Class 5 -- wrong exit class: a number out of the range of a double is bad input (exit 2)
// naming file, line, column and key in JSON, file, line and column in CSV, and says so.
TEST_F(Hostile, NumbersOutOfRangeAreBadInput) {
  const std::string big_ship = Replace(ReadWholeFile(Path("ship.json")),
                                       "\"diameter_m\": {\"value\": 5.0,",
                                       "\"diameter_m\": {\"value\": 1e400,");
  Write("big_ship.json", big_ship);
  // Where the edited number is, counted here from the text (line and column are 1-based).
  const std::size_t at = big_ship.find("1e400");
  ASSERT_NE(at, std::string::npos);
  const std::size_t line = 1 + static_cast<std::size_t>(
                                   std::count(big_ship.begin(), big_ship.begin() + static_cast<long>(at), '\n'));
  const std::size_t column = at - big_ship.rfind('\n', at);
  const std::string where = "big_ship.json:" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  Write("big.csv", "a_m,b_m,y_n\n1,2,3\n4,1e400,6\n");
  const auto before = Snapshot();
  const CliResult j = RunCli("simulate --ship " + Path("big_ship.json") + " --scenario " + Path("scenario.json"));
  EXPECT_EQ(j.exit_code, 2) << j.all();
  EXPECT_NE(j.err.find(where), std::string::npos) << where << "\n" << j.err;
  EXPECT_NE(j.err.find("propeller.diameter_m.value: number '1e400' is out of range"), std::string::npos)
      << j.err;
  const CliResult c = RunCli("csv check " + Path("big.csv"));
  EXPECT_EQ(c.exit_code, 2) << c.all();
  EXPECT_NE(c.err.find(Path("big.csv") + ":3: column 'b_m' (2): '1e400' is out of range"),
            std::string::npos)
      << c.err;
  EXPECT_EQ(Snapshot(), before);
  ExpectNoTemporaryFiles();
}

// Class 6 -- destroyed inputs: an output equal to an input or to another output is refused
// before any work, and a --record that cannot be written leaves an existing model untouched.
TEST_F(Hostile, OutputsNeverOverwriteInputs) {
  ASSERT_EQ(RunCli(Train("--out " + Path("m.json"))).exit_code, 0);
  const auto before = Snapshot();
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {Train("--out " + Path("data.csv")), "--out '" + Path("data.csv") + "' is the same file as --data"},
      {Train("--out " + Path("m.json") + " --record " + Path("m.json")),
       "--record '" + Path("m.json") + "' is the same file as --out"},
      {Train("--out " + Path("m.json") + " --record " + (dir_ / "sub" / ".." / "data.csv").string()),
       "is the same file as --data"},
      {Train("--out " + Path("m.json") + " --record " + Path("missing/record.csv")), "does not exist"},
      {"predict --model " + Path("m.json") + " --data " + Path("data.csv") + " --out " + Path("data.csv"),
       "--out '" + Path("data.csv") + "' is the same file as --data"},
      {"predict --model " + Path("m.json") + " --data " + Path("data.csv") + " --out " + Path("m.json"),
       "is the same file as --model"},
      {"simulate --ship " + Path("ship.json") + " --scenario " + Path("scenario.json") + " --out " +
           Path("scenario.json"),
       "is the same file as --scenario"},
  };
  fs::create_directories(dir_ / "sub");
  for (const Case& c : cases) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.all();
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    for (const auto& [name, text] : before) EXPECT_EQ(ReadWholeFile(Path(name)), text) << name;
  }
  ExpectNoTemporaryFiles();
}

// Class 7 -- the tool cannot read its own outputs: `csv check` reads the nan that a training
// record and predict (rows without delay history) write, and counts it.
TEST_F(Hostile, CsvCheckReadsWhatPropsenseWrites) {
  ASSERT_EQ(RunCli("train --data " + Path("data.csv") +
                   " --inputs a_m@0,3 --outputs y_n --hidden 2 --epochs 5 --division block:0.7,0.15,0.15 --quiet --out " +
                   Path("m.json") + " --record " + Path("record.csv"))
                .exit_code,
            0);
  ASSERT_EQ(RunCli("predict --quiet --model " + Path("m.json") + " --data " + Path("data.csv") +
                   " --out " + Path("p.csv"))
                .exit_code,
            0);
  ASSERT_NE(ReadWholeFile(Path("p.csv")).find("\nnan\n"), std::string::npos);
  ASSERT_NE(ReadWholeFile(Path("record.csv")).find(",nan,"), std::string::npos);
  const auto before = Snapshot();
  for (const std::string name : {"record.csv", "p.csv"}) {
    const CliResult r = RunCli("csv check " + Path(name));
    EXPECT_EQ(r.exit_code, 0) << name << "\n" << r.all();
  }
  const CliResult p = RunCli("csv check " + Path("p.csv"));
  EXPECT_NE(p.out.find("nan 3"), std::string::npos) << p.out;  // delays 0 and 3: three rows
  EXPECT_EQ(Snapshot(), before);
  ExpectNoTemporaryFiles();
}

// Class 8 -- leftovers: SIGTERM or SIGINT while predict streams its output removes the
// temporary file (and the target is never half-written).
TEST_F(Hostile, SignalDuringPredictLeavesNoTemporaryFile) {
  ASSERT_EQ(RunCli(Train("--out " + Path("m.json"))).exit_code, 0);
  {
    std::ofstream big(Path("big.csv"));
    big << "time_s,a_m,b_m\n";
    for (int i = 0; i < 3000000; ++i) big << i << "," << (i % 17) * 0.05 << "," << (i % 13) * 0.07 << "\n";
  }
  const auto before = Snapshot();
  for (const int signal_number : {SIGTERM, SIGINT}) {
    const std::string cli = PROPSENSE_CLI;
    const std::string model = Path("m.json"), data = Path("big.csv"), out = Path("p.csv");
    std::vector<const char*> argv = {cli.c_str(), "predict", "--quiet", "--chunk-rows", "1000",
                                     "--model", model.c_str(), "--data", data.c_str(),
                                     "--out", out.c_str(), nullptr};
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, cli.c_str(), nullptr, nullptr, const_cast<char**>(argv.data()),
                            environ),
              0);
    // Wait until the temporary output exists, then signal.
    bool seen = false;
    for (int k = 0; k < 400 && !seen; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      for (const auto& e : fs::directory_iterator(dir_)) {
        seen = seen || e.path().filename().string().find("p.csv.tmp.") == 0;
      }
    }
    EXPECT_TRUE(seen) << "predict finished before the signal; make big.csv larger";
    ::kill(pid, signal_number);
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
    EXPECT_FALSE(fs::exists(out));
    ExpectNoTemporaryFiles();
  }
  EXPECT_EQ(Snapshot(), before);
}

// Class 9 -- unclear messages: CR-only and mixed line endings are said to be line endings (not
// a field count); a directory given as a file is called a directory (not "empty file").
TEST_F(Hostile, MessagesSayWhatIsWrong) {
  Write("cr.csv", "a_m,b_m\r1,2\r3,4\r");
  Write("mixed.csv", "a_m,b_m\n1,2\r3,4\n");
  fs::create_directories(dir_ / "folder.csv");
  const auto before = Snapshot();
  const CliResult cr = RunCli("csv check " + Path("cr.csv"));
  EXPECT_EQ(cr.exit_code, 2);
  EXPECT_NE(cr.err.find(Path("cr.csv") + ":1: carriage return inside a line: line endings are CR-only or mixed"),
            std::string::npos)
      << cr.err;
  const CliResult mixed = RunCli("csv check " + Path("mixed.csv"));
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.err.find(Path("mixed.csv") + ":2: carriage return inside a line"), std::string::npos)
      << mixed.err;
  const CliResult folder = RunCli(Train("--out " + Path("m.json")).replace(
      std::string("train --data ").size(), Path("data.csv").size(), Path("folder.csv")));
  EXPECT_EQ(folder.exit_code, 2) << folder.all();
  EXPECT_NE(folder.err.find(Path("folder.csv") + ": is a directory, expected a regular file"),
            std::string::npos)
      << folder.err;
  // A scenario step that does not divide the ship's control periods is the scenario's step_s.
  Write("step.json", Replace(ReadWholeFile(Path("scenario.json")), "\"step_s\": 0.05", "\"step_s\": 0.07"));
  const CliResult step = RunCli("simulate --ship " + Path("ship.json") + " --scenario " + Path("step.json"));
  EXPECT_EQ(step.exit_code, 2) << step.all();
  EXPECT_NE(step.err.find("step.json: step_s (0.07 s) must divide sensor_period_s (0.1 s, "), std::string::npos)
      << step.err;
  EXPECT_NE(step.err.find("ship.json control_periods)"), std::string::npos) << step.err;
  EXPECT_EQ(Snapshot().size(), before.size() + 1);
  ExpectNoTemporaryFiles();
}

// Class 9b -- deep physics messages: a value the physics cannot take is reported by the file and
// key that hold it, with the allowed range, before the run (a stiff engine lag against RK4's
// step, an external force beyond the hull table), or with both files and the bounding key when
// it surfaces during the run (a hull table below the ship's speed); never a bare
// "ship_speed_mps inf outside the tabulated range".
TEST_F(Hostile, DeepPhysicsErrorsNameTheFileAndKey) {
  const std::string ship = ReadWholeFile(Path("ship.json"));
  Write("stiff.json", Replace(ship, "\"torque_time_constant_s\": {\"value\": 0.12",
                              "\"torque_time_constant_s\": {\"value\": 0.001"));
  Write("short_table.json", Replace(ship, "\"table_max_speed_mps\": {\"value\": 13.0",
                                    "\"table_max_speed_mps\": {\"value\": 3.0"));
  Write("storm.json", Replace(ReadWholeFile(Path("scenario.json")),
                              "\"external_force_n\": {\"initial\": 0.0",
                              "\"external_force_n\": {\"initial\": 1e12"));
  const auto before = Snapshot();
  const CliResult stiff = RunCli("simulate --ship " + Path("stiff.json") + " --scenario " + Path("scenario.json"));
  EXPECT_EQ(stiff.exit_code, 2) << stiff.all();
  EXPECT_NE(stiff.err.find("scenario.json: step_s: 0.05 s is too long for RK4 with stiff.json"),
            std::string::npos) << stiff.err;
  EXPECT_NE(stiff.err.find("stiff.json engine.torque_time_constant_s"), std::string::npos) << stiff.err;
  const CliResult storm = RunCli("simulate --ship " + Path("ship.json") + " --scenario " + Path("storm.json"));
  EXPECT_EQ(storm.exit_code, 2) << storm.all();
  EXPECT_NE(storm.err.find("storm.json: external_force_n.initial: 1e+12 N outside the allowed range"),
            std::string::npos) << storm.err;
  const CliResult table = RunCli("simulate --ship " + Path("short_table.json") + " --scenario " + Path("scenario.json"));
  EXPECT_EQ(table.exit_code, 2) << table.all();
  EXPECT_NE(table.err.find("scenario.json with short_table.json, during the run:"), std::string::npos)
      << table.err;
  EXPECT_NE(table.err.find("short_table.json hull.table_max_speed_mps (3 m/s)"), std::string::npos)
      << table.err;
  EXPECT_EQ(Snapshot(), before);
  ExpectNoTemporaryFiles();
}

}  // namespace
