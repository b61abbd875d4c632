#pragma once
// A table of named columns read from or written to CSV. Numeric columns are stored in one
// column-major matrix (rows = records, one contiguous column per field); a few text columns
// (e.g. a `split` column holding train/validation/test) are kept as strings.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace propsense::train {

class Table {
 public:
  Table() = default;
  // Numeric columns only; values is rows x names.size().
  Table(std::vector<std::string> names, Eigen::MatrixXd values);

  Eigen::Index num_rows() const { return num_rows_; }
  // All columns, numeric and text, in file order.
  const std::vector<std::string>& column_names() const { return names_; }
  std::vector<std::string> numeric_column_names() const;

  bool HasColumn(const std::string& name) const;
  bool IsTextColumn(const std::string& name) const;

  // Throws InputError naming the column and the table's source when absent or of the other kind.
  Eigen::Index NumericIndex(const std::string& name) const;
  Eigen::Ref<const Eigen::VectorXd> Column(const std::string& name) const;
  Eigen::Ref<Eigen::VectorXd> MutableColumn(const std::string& name);
  const std::vector<std::string>& TextColumn(const std::string& name) const;

  // rows x numeric columns, in the order of numeric_column_names().
  const Eigen::MatrixXd& numeric() const { return numeric_; }

  // Appends a column; throws InputError on a duplicate name or a row-count mismatch.
  void AddColumn(const std::string& name, const Eigen::Ref<const Eigen::VectorXd>& values);
  void AddTextColumn(const std::string& name, std::vector<std::string> values);

  // Rows selected by index, in the given order (text columns and source lines follow).
  Table SelectRows(const std::vector<Eigen::Index>& rows) const;

  // Where the table came from, for error messages ("file.csv" or "<memory>").
  const std::string& source() const { return source_; }
  void set_source(std::string source) { source_ = std::move(source); }
  // 1-based line number in the source file of each row (empty when not read from a file).
  const std::vector<std::size_t>& source_lines() const { return source_lines_; }
  void set_source_lines(std::vector<std::size_t> lines) { source_lines_ = std::move(lines); }
  // Comment lines (without the leading '#') read from or to be written to the file header.
  std::vector<std::string>& comments() { return comments_; }
  const std::vector<std::string>& comments() const { return comments_; }

 private:
  struct Slot {
    bool text = false;
    Eigen::Index index = 0;  // into numeric_ columns or text_
  };
  const Slot* FindSlot(const std::string& name) const;
  void CheckRowCount(Eigen::Index rows, const std::string& name) const;

  std::vector<std::string> names_;
  std::vector<Slot> slots_;
  Eigen::MatrixXd numeric_;
  std::vector<std::vector<std::string>> text_;
  Eigen::Index num_rows_ = 0;
  bool has_columns_ = false;
  std::string source_ = "<memory>";
  std::vector<std::size_t> source_lines_;
  std::vector<std::string> comments_;
};

}  // namespace propsense::train
