#pragma once
// Shared fixture of the train/predict/evaluate command tests: a temporary folder holding
// data.csv (y_n = sin(a_m) + b_m^2 on 200 seeded points, with a split column), and a runner for
// the built binary (PROPSENSE_CLI) that captures exit code, stdout and stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "apps/run_cli.h"

namespace propsense_cli_test {

namespace fs = std::filesystem;

using Result = CliResult;

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("propsense_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    // y_n = sin(a_m) + b_m^2 on 200 seeded points, with a split column.
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::ostringstream csv;
    csv << "time_s,a_m,b_m,y_n,split\n";
    for (int i = 0; i < 200; ++i) {
      const double a = 2 * u(rng), b = 1.5 * u(rng);
      csv << i << "," << a << "," << b << "," << std::sin(a) + b * b << ","
          << (i % 5 == 3 ? "validation" : i % 5 == 4 ? "test" : "train") << "\n";
    }
    Write("data.csv", csv.str());
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  void Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
  }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  Result Run(const std::string& args) const { return RunCli(args); }
  std::string TrainArgs(const std::string& inputs = "a_m,b_m", const std::string& outputs = "y_n",
                        const std::string& hidden = "8") const {
    return "train --data " + Path("data.csv") + " --inputs " + inputs + " --outputs " + outputs +
           " --hidden " + hidden + " --seed 3 --quiet";
  }

  fs::path dir_;
};

}  // namespace propsense_cli_test
