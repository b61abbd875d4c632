// The `propsense` application (apps/propsense/app.cc): help and version exit 0, usage errors
// exit 2, a run that fails (a solver failure) exits 1 — the exit classes README promises.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "apps/run_cli.h"
#include "propsense/version.h"

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::CliResult;
using propsense_cli_test::ReadWholeFile;
using propsense_cli_test::RunCli;

TEST(App, HelpExitsZeroAndListsEveryCommand) {
  const CliResult r = RunCli("--help");
  EXPECT_EQ(r.exit_code, 0) << r.all();
  for (const char* command : {"datasets", "evaluate", "export", "fit", "monitor", "predict",
                              "simulate", "study", "train"}) {
    EXPECT_NE(r.out.find(command), std::string::npos) << command << " not in:\n" << r.out;
  }
  const CliResult sub = RunCli("train --help");
  EXPECT_EQ(sub.exit_code, 0) << sub.all();
  EXPECT_NE(sub.out.find("--outputs"), std::string::npos) << sub.out;
}

TEST(App, VersionExitsZeroAndPrintsTheBuildsVersion) {
  const CliResult r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.all();
  EXPECT_EQ(r.out, std::string("propsense ") + PROPSENSE_VERSION + "\n");
}

TEST(App, UsageErrorsExitTwo) {
  EXPECT_EQ(RunCli("").exit_code, 2);                // a command is required
  EXPECT_EQ(RunCli("no-such-command").exit_code, 2);
  EXPECT_EQ(RunCli("train --no-such-option").exit_code, 2);
}

// A solver failure: gradient descent with a learning rate of 1e300 overflows the cost in its
// first step in every restart; the run fails (exit 1, "failed"), not the input (exit 2), and an
// existing model file is left as it was.
TEST(App, ASolverFailureExitsOneAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / ("propsense_app_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream data(dir / "d.csv");
    data << "a_m,b_m,y_n\n";
    for (int i = 0; i < 60; ++i) {
      const double a = -1.0 + 2.0 * ((i * 37) % 60) / 59.0, b = -1.0 + 2.0 * ((i * 11) % 60) / 59.0;
      data << a << "," << b << "," << a - 2.0 * b << "\n";
    }
    std::ofstream(dir / "m.json") << "previous model\n";
  }
  const CliResult r = RunCli("train --data " + (dir / "d.csv").string() +
                             " --inputs a_m,b_m --outputs y_n --hidden 3 --algorithm gd "
                             "--learning-rate 1e300 --epochs 50 --out " + (dir / "m.json").string());
  EXPECT_EQ(r.exit_code, 1) << r.all();
  EXPECT_NE(r.err.find("failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("non_finite"), std::string::npos) << r.err;
  EXPECT_EQ(ReadWholeFile(dir / "m.json"), "previous model\n");
  fs::remove_all(dir);
}

}  // namespace
