// `propsense csv check FILE`: reads a CSV strictly and prints its columns, ranges, row count.
// (Issue 3 adds `datasets describe` with units and provenance on top of the same reader.)
#include <iomanip>
#include <iostream>

#include "command.h"
#include "propsense/train/csv.h"

namespace propsense::app {
namespace {

CommandRun SetupCsvCheck(CLI::App& parent) {
  auto* csv = parent.add_subcommand("csv", "CSV utilities");
  csv->require_subcommand(1);
  auto* check = csv->add_subcommand("check", "Read a CSV file strictly; print columns and ranges");
  auto path = std::make_shared<std::string>();
  check->add_option("file", *path, "CSV file")->required();
  return [path, csv]() -> int {
    if (!csv->got_subcommand("check")) return kExitBadInput;
    const train::Table table = train::ReadCsv(*path);
    std::cout << *path << ": " << table.num_rows() << " rows, " << table.column_names().size()
              << " columns\n";
    for (const auto& name : table.column_names()) {
      if (table.IsTextColumn(name)) {
        std::cout << "  " << std::left << std::setw(32) << name << " text\n";
        continue;
      }
      const auto col = table.Column(name);
      std::cout << "  " << std::left << std::setw(32) << name << " min "
                << (col.size() ? col.minCoeff() : 0.0) << "  max "
                << (col.size() ? col.maxCoeff() : 0.0) << "\n";
    }
    return kExitOk;
  };
}

}  // namespace
PROPSENSE_REGISTER_COMMAND("csv", SetupCsvCheck);
}  // namespace propsense::app
