// End-to-end tests of `propsense main` (the built binary).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include "apps/run_cli.h"

namespace {

using propsense_cli_test::CliResult;
using propsense_cli_test::RunCli;


std::string Source(const std::string& relative) {
  return std::string(PROPSENSE_SOURCE_DIR) + "/" + relative;
}

TEST(MainCommand, SimulatesEveryShippedScenario) {
  const CliResult r = RunCli("main --root " + std::string(PROPSENSE_SOURCE_DIR));
  ASSERT_EQ(r.exit_code, 0) << r.all();
  int scenarios = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(Source("datasets/scenarios"))) {
    if (entry.path().extension() == ".json") {
      ++scenarios;
      EXPECT_NE(r.all().find("scenario " + entry.path().stem().string() + " "), std::string::npos);
    }
  }
  EXPECT_NE(r.all().find(std::to_string(scenarios) + " scenarios"), std::string::npos);
}

TEST(MainCommand, MissingRootIsAnInputError) {
  const CliResult r = RunCli("main --root /nonexistent/propsense");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.all().find("--root"), std::string::npos);
}

}  // namespace
