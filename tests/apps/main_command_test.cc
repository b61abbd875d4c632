// End-to-end tests of `propsense main` (the built binary).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

struct Result {
  int exit_code = -1;
  std::string out;
};

Result RunCli(const std::string& args) {
  const std::string command = std::string(PROPSENSE_CLI) + " " + args + " 2>&1";
  Result r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.out += buffer.data();
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Source(const std::string& relative) {
  return std::string(PROPSENSE_SOURCE_DIR) + "/" + relative;
}

TEST(MainCommand, SimulatesEveryShippedScenario) {
  const Result r = RunCli("main --root " + std::string(PROPSENSE_SOURCE_DIR));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  int scenarios = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(Source("datasets/scenarios"))) {
    if (entry.path().extension() == ".json") {
      ++scenarios;
      EXPECT_NE(r.out.find("scenario " + entry.path().stem().string() + " "), std::string::npos);
    }
  }
  EXPECT_NE(r.out.find(std::to_string(scenarios) + " scenarios"), std::string::npos);
}

TEST(MainCommand, MissingRootIsAnInputError) {
  const Result r = RunCli("main --root /nonexistent/propsense");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--root"), std::string::npos);
}

}  // namespace
