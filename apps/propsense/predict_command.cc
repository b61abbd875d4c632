// `propsense predict`: applies a model file to a CSV file and writes one column per output.
#include <iostream>
#include <memory>

#include "command.h"
#include "propsense/train/csv.h"
#include "propsense/train/model.h"
#include "propsense/train/trainer.h"

namespace propsense::app {
namespace {

struct PredictArgs {
  std::string model, data, out;
  bool clamp = false, flags = false, quiet = false;
};

CommandRun SetupPredict(CLI::App& parent) {
  auto* cmd = parent.add_subcommand("predict", "Predict the model outputs for every row of a CSV file");
  auto a = std::make_shared<PredictArgs>();
  cmd->add_option("--model", a->model, "model file written by `propsense train`")->required();
  cmd->add_option("--data", a->data, "CSV file with the model's input columns")->required();
  cmd->add_option("--out", a->out, "CSV file to write: one column per model output")->required();
  cmd->add_flag("--clamp", a->clamp, "clamp inputs to the training range before predicting");
  cmd->add_flag("--flags", a->flags,
                "also write `valid` (full delay history) and `extrapolating` (0/1) columns");
  cmd->add_flag("--quiet", a->quiet, "print nothing on success");
  return [a]() -> int {
    const train::Model model = train::LoadModel(a->model);
    const train::Table table = train::ReadDataCsv(a->data);
    train::PredictOptions options;
    options.clamp_to_training_range = a->clamp;
    const train::Prediction p = train::Predict(model, table, options);
    train::Table out(p.outputs, p.values.transpose());
    if (a->flags) {
      Eigen::VectorXd valid(table.num_rows()), extrapolating(table.num_rows());
      for (Eigen::Index i = 0; i < table.num_rows(); ++i) {
        valid(i) = p.valid[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
        extrapolating(i) = p.extrapolating[static_cast<std::size_t>(i)] ? 1.0 : 0.0;
      }
      out.AddColumn("valid", valid);
      out.AddColumn("extrapolating", extrapolating);
    }
    out.comments().push_back(" predicted by propsense from model " + a->model + " on " + a->data);
    train::WriteCsv(a->out, out);
    if (!a->quiet) {
      std::cout << a->out << ": " << table.num_rows() << " rows, "
                << (table.num_rows() - p.num_valid) << " without full delay history (nan), "
                << p.num_extrapolating << " outside the training range"
                << (a->clamp ? " (clamped)" : "") << "\n";
    }
    return kExitOk;
  };
}

}  // namespace
PROPSENSE_REGISTER_COMMAND("predict", SetupPredict);
}  // namespace propsense::app
