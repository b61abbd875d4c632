// Runs the built `propsense` binary (PROPSENSE_CLI) on small CSV files in a temporary folder.
#include <nlohmann/json.hpp>

#include "apps/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::Result;
class PredictCommand : public propsense_cli_test::CliFixture {};

TEST_F(PredictCommand, PredictWritesOneColumnPerOutputAndOneRowPerInputRow) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm lm --out " + Path("m.json")).exit_code, 0);
  Write("new.csv", "a_m,b_m\n0.5,0.5\n-1,0\n1.5,-1\n");
  const Result r = Run("predict --model " + Path("m.json") + " --data " + Path("new.csv") +
                       " --out " + Path("p.csv") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream p(Slurp(Path("p.csv")));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(p, line)) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "y_n");
  EXPECT_NEAR(std::stod(lines[1]), std::sin(0.5) + 0.25, 0.1);
  EXPECT_NEAR(std::stod(lines[2]), std::sin(-1.0), 0.1);
}

TEST_F(PredictCommand, FlagsMarkRowsWithoutDelayHistoryAndOutsideTheTrainingRange) {
  ASSERT_EQ(Run(TrainArgs("a_m@0,1,b_m") + " --algorithm lm --division block:0.7,0.15,0.15 --out " +
                Path("m.json")).exit_code,
            0);
  // Row 0 has no history for a_m@1; row 2 has a_m = 5, far outside [-2, 2].
  Write("new.csv", "time_s,a_m,b_m\n0,0.5,0.5\n1,-1,0\n2,5,-1\n");
  const Result r = Run("predict --model " + Path("m.json") + " --data " + Path("new.csv") +
                       " --out " + Path("p.csv") + " --flags");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1 without full delay history"), std::string::npos) << r.out;
  std::istringstream p(Slurp(Path("p.csv")));
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(p, line)) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "y_n,valid,extrapolating");
  EXPECT_EQ(lines[1], "nan,0,0");
  EXPECT_EQ(lines[2].substr(lines[2].find(',')), ",1,0");
  EXPECT_EQ(lines[3].substr(lines[3].find(',')), ",1,1");
}

TEST_F(PredictCommand, MissingInputColumnExitsWithTwo) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm lm --epochs 5 --out " + Path("m.json")).exit_code, 0);
  Write("new.csv", "a_m\n0.5\n");
  const Result r = Run("predict --model " + Path("m.json") + " --data " + Path("new.csv") +
                       " --out " + Path("p.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'b_m'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("p.csv")));
}

}  // namespace
