// Runs the built `propsense` binary (PROPSENSE_CLI) on small CSV files in a temporary folder.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

class TrainCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("propsense_train_cli_" + std::to_string(::getpid()) + "_" +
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
  Result Run(const std::string& args) const {
    const std::string out = Path("stdout.txt"), err = Path("stderr.txt");
    const std::string command =
        std::string(PROPSENSE_CLI) + " " + args + " >" + out + " 2>" + err + " </dev/null";
    const int status = std::system(command.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }
  std::string TrainArgs(const std::string& inputs = "a_m,b_m", const std::string& outputs = "y_n",
                        const std::string& hidden = "8") const {
    return "train --data " + Path("data.csv") + " --inputs " + inputs + " --outputs " + outputs +
           " --hidden " + hidden + " --seed 3 --quiet";
  }

  fs::path dir_;
};

TEST_F(TrainCommand, TrainsWritesModelAndRecordAndPrintsJson) {
  const Result r = Run(TrainArgs() + " --algorithm lm --epochs 200 --out " + Path("m.json") +
                       " --record " + Path("record.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"stop_reason", "epochs", "training_time_s", "best_epoch", "train_perf",
                          "validation_perf", "test_perf"}) {
    EXPECT_TRUE(j.contains(key)) << key << "\n" << r.out;
  }
  EXPECT_LE(j["epochs"].get<int>(), 200);
  EXPECT_LT(j["test_perf"].get<double>(), 0.01);
  const nlohmann::json model = nlohmann::json::parse(Slurp(Path("m.json")));
  EXPECT_EQ(model["format_version"], 1);
  EXPECT_EQ(model["outputs"][0]["column"], "y_n");
  EXPECT_EQ(model["outputs"][0]["unit"], "n");
  EXPECT_EQ(model["data"]["fnv1a64"].get<std::string>().size(), 16u);
  const std::string record = Slurp(Path("record.csv"));
  EXPECT_EQ(record.substr(0, record.find('\n')),
            "epoch,time_s,train_perf,validation_perf,test_perf,gradient_norm,step,mu,lambda,"
            "validation_failures");
}

TEST_F(TrainCommand, PredictWritesOneColumnPerOutputAndOneRowPerInputRow) {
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

TEST_F(TrainCommand, EvaluatePrintsMetricsAsJson) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm lm --division column:split --out " + Path("m.json"))
                .exit_code,
            0);
  const Result r = Run("evaluate --model " + Path("m.json") + " --data " + Path("data.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["rows_used"], 200);
  EXPECT_LT(j["metrics"]["y_n"]["rmse"].get<double>(), 0.1);
  EXPECT_GT(j["metrics"]["y_n"]["r"].get<double>(), 0.99);
}

TEST_F(TrainCommand, MaxFailZeroDisablesValidationStopping) {
  const Result r = Run(TrainArgs() + " --algorithm scg --epochs 40 --max-fail 0 --out " +
                       Path("m.json") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NE(j["stop_reason"], "max_fail");
}

TEST_F(TrainCommand, BadInputExitsWithTwoAndAMessage) {
  Result r = Run(TrainArgs("a_m,rpm") + " --out " + Path("m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no column 'rpm'"), std::string::npos) << r.err;
  r = Run(TrainArgs() + " --division shuffle --out " + Path("m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("division 'shuffle'"), std::string::npos) << r.err;
  r = Run(TrainArgs() + " --algorithm adam --out " + Path("m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--algorithm 'adam'"), std::string::npos) << r.err;
  r = Run(TrainArgs("a_m,b_m", "a_m") + " --out " + Path("m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("both an input and an output"), std::string::npos) << r.err;
  Write("broken.json", "{\"format\": \"propsense-model\"");
  r = Run("predict --model " + Path("broken.json") + " --data " + Path("data.csv") + " --out " +
          Path("p.csv"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not a valid model file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(Path("m.json")));
}

TEST_F(TrainCommand, DivergedRunExitsWithOneAndWritesNoModel) {
  const Result r = Run(TrainArgs("a_m,b_m", "y_n", "0") + " --algorithm incremental --learning-rate 10000 --out " +
                       Path("m.json") + " --json");
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_FALSE(fs::exists(Path("m.json")));
  EXPECT_NE(r.err.find("no model written"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["success"], false);
  EXPECT_EQ(j["stop_reason"], "non_finite_cost");
}

}  // namespace
