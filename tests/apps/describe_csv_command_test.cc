// `propsense csv check FILE` (describe_csv_command.cc): ranges of every column, nan/inf accepted
// and counted (what `--record` and `predict` write), malformed files exit 2 naming the line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "apps/run_cli.h"

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::CliResult;
using propsense_cli_test::RunCli;

fs::path TestFile(const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path path = fs::temp_directory_path() /
                        ("propsense_csv_check_" + std::to_string(::getpid()) + "_" + info->name() + ".csv");
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(CsvCheck, PrintsRowsAndTheRangeOfEveryColumnOfAShippedFile) {
  const CliResult r =
      RunCli("csv check " + std::string(PROPSENSE_SOURCE_DIR) + "/datasets/towing_tank.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("towing_tank.csv: 435 rows, 6 columns"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("displacement_t                   min 16500  max 23500"), std::string::npos)
      << r.out;
}

TEST(CsvCheck, AcceptsAndCountsNanAndInf) {
  const fs::path file = TestFile("a_m,b_n\n1,nan\n2,3\ninf,4\n");
  const CliResult r = RunCli("csv check " + file.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(": 3 rows, 2 columns"), std::string::npos) << r.out;
  // The ranges are of the finite values; the non-finite ones are counted by kind.
  EXPECT_NE(r.out.find("a_m                              min 1  max 2  inf 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("b_n                              min 3  max 4  nan 1"), std::string::npos) << r.out;
  fs::remove(file);
}

TEST(CsvCheck, AMalformedFileExitsTwoNamingLineAndColumn) {
  const fs::path file = TestFile("a,b\n1,2\n3,x\n");
  const CliResult r = RunCli("csv check " + file.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(file.string() + ":3: column 'b' (2): 'x' is not a number"), std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  fs::remove(file);
}

}  // namespace
