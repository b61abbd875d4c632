// Runs the built `propsense` binary (PROPSENSE_CLI) on small CSV files in a temporary folder.
#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using propsense_cli_test::Result;
class TrainCommand : public propsense_cli_test::CliFixture {};

TEST_F(TrainCommand, TrainsWritesModelAndRecordAndPrintsJson) {
  const Result r = Run(TrainArgs() + " --algorithm lm --epochs 200 --out " + Path("m.json") +
                       " --record " + Path("record.csv") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"stop_reason", "epochs", "training_time_s", "best_epoch", "train_perf",
                          "validation_perf", "test_perf"}) {
    EXPECT_TRUE(j.contains(key)) << key << "\n" << r.out;
  }
  // The epoch count agrees with the stop reason: 200 exactly when the epoch limit stopped it.
  const int epochs = j["epochs"].get<int>();
  EXPECT_GE(epochs, 1);
  if (j["stop_reason"] == "max_epochs") {
    EXPECT_EQ(epochs, 200);
  } else {
    EXPECT_LT(epochs, 200) << j["stop_reason"];
  }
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
  // One record row per epoch and one for the initial weights (epoch 0 .. epochs).
  const auto rows = std::count(record.begin(), record.end(), '\n') - 1;
  EXPECT_EQ(rows, epochs + 1);
  const std::size_t last_row = record.rfind('\n', record.size() - 2) + 1;
  EXPECT_EQ(std::stoi(record.substr(last_row, record.find(',', last_row) - last_row)), epochs);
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
  EXPECT_NE(r.err.find("broken.json:1:29: format: invalid JSON"), std::string::npos) << r.err;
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

namespace {

using propsense_cli_test::Result;
class TrainResume : public propsense_cli_test::CliFixture {};

std::string Weights(const std::string& model_text) {
  return nlohmann::json::parse(model_text)["weights"].dump();
}

TEST_F(TrainResume, InitWithZeroEpochsKeepsTheWeightsAndAMismatchIsExitTwo) {
  ASSERT_EQ(Run(TrainArgs() + " --algorithm scg --epochs 20 --out " + Path("a.json")).exit_code, 0);
  Result r = Run(TrainArgs() + " --algorithm lm --epochs 0 --init " + Path("a.json") + " --out " +
                 Path("b.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Weights(Slurp(Path("b.json"))), Weights(Slurp(Path("a.json"))));
  r = Run(TrainArgs("a_m,b_m", "y_n", "5") + " --init " + Path("a.json") + " --out " + Path("c.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("hidden sizes differs: the model has 8, this run has 5"), std::string::npos) << r.err;
  r = Run(TrainArgs() + " --restarts 2 --init " + Path("a.json") + " --out " + Path("c.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("restarts must be 1"), std::string::npos) << r.err;
  r = Run(TrainArgs() + " --refit-scalers --out " + Path("c.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_FALSE(fs::exists(Path("c.json")));
}

TEST_F(TrainResume, ACheckpointedRunResumedEqualsTheUninterruptedRun) {
  const std::string common = TrainArgs() + " --algorithm bfgs --epochs 40 --max-fail 0";
  ASSERT_EQ(Run(common + " --out " + Path("full.json")).exit_code, 0);
  // A run cut short: --checkpoint-every leaves the state of epoch 10 behind. The file of a run
  // that finished says so, and resuming it only rewrites the model.
  ASSERT_EQ(Run(common + " --checkpoint " + Path("ck.json") + " --checkpoint-every 10 --out " +
                Path("again.json")).exit_code, 0);
  Result r = Run(common + " --resume " + Path("ck.json") + " --out " + Path("resumed.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(Weights(Slurp(Path("resumed.json"))), Weights(Slurp(Path("full.json"))));
  // Other options than the checkpoint's: exit 2 naming the option.
  r = Run(TrainArgs() + " --algorithm bfgs --epochs 41 --max-fail 0 --resume " + Path("ck.json") +
          " --out " + Path("other.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("epochs = 40"), std::string::npos) << r.err;
  // Threads inside one training change the reduction's rounding, so they are part of what a
  // resume must repeat; out of range is a usage error.
  r = Run(common + " --training-threads 2 --resume " + Path("ck.json") + " --out " +
          Path("other.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("training_threads = 1, this run has training_threads = 2"), std::string::npos)
      << r.err;
  r = Run(common + " --training-threads -1 --out " + Path("other.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--training-threads"), std::string::npos) << r.err;
  // A damaged checkpoint is bad input naming the field.
  Write("bad.json", "{\"format\":\"propsense-training-checkpoint\",\"format_version\":1,"
                    "\"fingerprint\":[],\"command\":\"\",\"restarts\":[{\"status\":\"running\","
                    "\"state\":{}}]}");
  r = Run(common + " --resume " + Path("bad.json") + " --out " + Path("other.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("restarts[0].state.algorithm"), std::string::npos) << r.err;
  r = Run("train --quiet --resume " + Path("missing.json"));
  EXPECT_EQ(r.exit_code, 2);
  r = Run("train --quiet --epochs 10");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--data is required"), std::string::npos) << r.err;
  r = Run(common + " --checkpoint-every 5 --out " + Path("other.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("needs --checkpoint"), std::string::npos) << r.err;
}

TEST_F(TrainResume, SigintStopsCleanlyWithAnInterruptedModelAndALoadableCheckpoint) {
  // A larger problem than the fixture's, so that training is surely under way at the signal.
  std::ostringstream csv;
  csv << "a_m,b_m,c_m,y_n\n";
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const double a = u(rng), b = u(rng), c = u(rng);
    csv << a << "," << b << "," << c << "," << std::sin(3 * a) * b + c * c << "\n";
  }
  Write("big.csv", csv.str());
  const std::string ck = Path("ck.json");
  const std::string command = std::string("exec ") + PROPSENSE_CLI + " train --data " + Path("big.csv") +
                              " --inputs a_m,b_m,c_m --outputs y_n --hidden 30 --algorithm scg"
                              " --epochs 300 --max-fail 0 --quiet --json --checkpoint " + ck +
                              " --checkpoint-every 1 --out " + Path("m.json") + " >" +
                              Path("out.txt") + " 2>" + Path("err.txt");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // The first checkpoint shows training has begun (and the handler is installed).
  for (int i = 0; i < 400 && !fs::exists(ck); ++i) ::usleep(10000);
  ASSERT_TRUE(fs::exists(ck)) << Slurp(Path("err.txt"));
  ::kill(child, SIGINT);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 1) << Slurp(Path("err.txt"));
  const nlohmann::json j = nlohmann::json::parse(Slurp(Path("out.txt")));
  EXPECT_EQ(j["stop_reason"], "interrupted");
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_NE(Slurp(Path("err.txt")).find("--resume"), std::string::npos);
  const nlohmann::json model = nlohmann::json::parse(Slurp(Path("m.json")));
  EXPECT_EQ(model["training"]["stop_reason"], "interrupted");
  const nlohmann::json checkpoint = nlohmann::json::parse(Slurp(ck));
  EXPECT_EQ(checkpoint["restarts"][0]["status"], "running");
  EXPECT_EQ(checkpoint["restarts"][0]["state"]["epoch"].get<int>() + 1,
            static_cast<int>(checkpoint["restarts"][0]["state"]["record"].size()));
  // No temporary file left behind.
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  // Resumed, the run ends with the weights of the uninterrupted run.
  const std::string args = "train --data " + Path("big.csv") +
                           " --inputs a_m,b_m,c_m --outputs y_n --hidden 30 --algorithm scg"
                           " --epochs 300 --max-fail 0 --quiet";
  // `--resume FILE` alone: the checkpoint repeats the run's options (here only --out differs).
  const Result resumed =
      Run("train --quiet --resume " + ck + " --checkpoint-every 100 --out " + Path("r.json"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ASSERT_EQ(Run(args + " --out " + Path("full.json")).exit_code, 0);
  EXPECT_EQ(Weights(Slurp(Path("r.json"))), Weights(Slurp(Path("full.json"))));
  EXPECT_EQ(nlohmann::json::parse(Slurp(ck))["restarts"][0]["status"], "finished");
}

TEST_F(TrainResume, PrecheltStopRulesFromTheCommandLine) {
  Result r = Run(TrainArgs() + " --algorithm rprop --division column:split --stop gl:1 --strip 5"
                               " --epochs 3000 --json --out " + Path("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stop_reason"], "early_stopping") << r.out;
  EXPECT_EQ(j["epochs"].get<int>() % 5, 0);
  EXPECT_EQ(j["best_epoch"].get<int>() % 5, 0);
  r = Run(TrainArgs() + " --algorithm rprop --stop up:2 --strip 3 --min-progress 0.1 --json --out " +
          Path("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["epochs"].get<int>() % 3, 0) << r.out;
  for (const char* bad : {"gl", "gl:0", "gl:-1", "up:1.5", "pq:x", "foo:2"}) {
    r = Run(TrainArgs() + " --stop " + bad + " --out " + Path("x.json"));
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("--stop"), std::string::npos) << r.err;
  }
}

}  // namespace

namespace {

// --initialization: MATLAB's initnw puts each first-layer row of a tansig layer at norm
// 1.4 S^(1/R) (calcnw: 0.7 S^(1/R) scaled to tansig's active region [-2, 2]); the paper's
// Nguyen-Widrow at 0.7 S^(1/R). One input, 4 hidden: |w| = 5.6 and 2.8 (0 epochs: the initial
// weights are the model's). MATLAB's is the default and its name "initnw" means it; "nw" the
// paper's. An unknown name is exit 2 naming the option.
class TrainInitialization : public propsense_cli_test::CliFixture {};

// The MATLAB release flags reach the trainer: for trainlm both old releases take the plain-sum
// step (same stopping rule too), so --matlab-2008 and --matlab-legacy-2002 train the same
// weights, and R2012b's mean-normalised step (the default) others. Both flags: exit 2.
TEST_F(TrainInitialization, MatlabReleaseFlagsChangeTheLevenbergMarquardtStep) {
  auto weights = [&](const std::string& flag, const std::string& name) {
    const Result r = Run(TrainArgs() + " --algorithm lm --epochs 5 --max-fail 0 " + flag +
                         " --out " + Path(name));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(Slurp(Path(name)))["weights"].dump();
  };
  const std::string w2008 = weights("--matlab-2008", "m2008.json");
  EXPECT_EQ(w2008, weights("--matlab-legacy-2002", "m2002.json"));
  EXPECT_NE(w2008, weights("", "m2012.json"));
  const Result both = Run(TrainArgs() + " --matlab-2008 --matlab-legacy-2002 --out " + Path("x.json"));
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("choose one MATLAB release"), std::string::npos) << both.err;
}

TEST_F(TrainInitialization, MatlabAndPaperNguyenWidrowScaleTheFirstLayer) {
  for (const auto& [name, norm] : {std::pair<std::string, double>{"nguyen-widrow-matlab", 5.6},
                                   std::pair<std::string, double>{"initnw", 5.6},
                                   std::pair<std::string, double>{"", 5.6},
                                   std::pair<std::string, double>{"nguyen-widrow", 2.8},
                                   std::pair<std::string, double>{"nw", 2.8}}) {
    const std::string option = name.empty() ? "" : " --initialization " + name;
    const Result r = Run(TrainArgs("a_m", "y_n", "4") + " --epochs 0" + option + " --out " +
                         Path(name + ".json"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json w = nlohmann::json::parse(Slurp(Path(name + ".json")))["weights"];
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(std::abs(w[k].get<double>()), norm, 1e-12) << name;
  }
  const Result bad = Run(TrainArgs() + " --epochs 0 --initialization orthogonal --out " + Path("x.json"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--initialization 'orthogonal'"), std::string::npos) << bad.err;
}

}  // namespace
