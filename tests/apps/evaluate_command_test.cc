// Runs the built `propsense` binary (PROPSENSE_CLI) on small CSV files in a temporary folder.
#include <nlohmann/json.hpp>

#include "apps/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::Result;
class EvaluateCommand : public propsense_cli_test::CliFixture {};

TEST_F(EvaluateCommand, EvaluatePrintsMetricsAsJson) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm lm --division column:split --out " + Path("m.json"))
                .exit_code,
            0);
  const Result r = Run("evaluate --model " + Path("m.json") + " --data " + Path("data.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows_used"], 200);
  EXPECT_LT(j["metrics"]["y_n"]["rmse"].get<double>(), 0.1);
  EXPECT_GT(j["metrics"]["y_n"]["r"].get<double>(), 0.99);
  // data.csv has a split column: one block of measures per split.
  EXPECT_EQ(j["splits"]["validation"]["y_n"]["count"], 40);
  EXPECT_EQ(j["splits"]["train"]["y_n"]["count"], 120);
}

TEST_F(EvaluateCommand, PrintsOneLinePerOutputAndRejectsDataWithoutTheOutput) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm lm --out " + Path("m.json")).exit_code, 0);
  Result r = Run("evaluate --model " + Path("m.json") + " --data " + Path("data.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("200 rows used"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  y_n: MSE "), std::string::npos) << r.out;
  Write("inputs_only.csv", "a_m,b_m\n0.5,0.5\n");
  r = Run("evaluate --model " + Path("m.json") + " --data " + Path("inputs_only.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'y_n'"), std::string::npos) << r.err;
}

}  // namespace
