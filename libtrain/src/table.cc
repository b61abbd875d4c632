#include "propsense/train/table.h"

#include <utility>

#include "propsense/train/error.h"

namespace propsense::train {

Table::Table(std::vector<std::string> names, Eigen::MatrixXd values) {
  if (static_cast<Eigen::Index>(names.size()) != values.cols()) {
    throw InputError("table: " + std::to_string(names.size()) + " column names for " +
                     std::to_string(values.cols()) + " columns of values");
  }
  num_rows_ = values.rows();
  has_columns_ = !names.empty();
  for (std::size_t k = 0; k < names.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (names[j] == names[k]) throw InputError("table: duplicate column '" + names[k] + "'");
    }
    slots_.push_back({false, static_cast<Eigen::Index>(k)});
  }
  names_ = std::move(names);
  numeric_ = std::move(values);
}

std::vector<std::string> Table::numeric_column_names() const {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < names_.size(); ++k) {
    if (!slots_[k].text) out.push_back(names_[k]);
  }
  return out;
}

const Table::Slot* Table::FindSlot(const std::string& name) const {
  for (std::size_t k = 0; k < names_.size(); ++k) {
    if (names_[k] == name) return &slots_[k];
  }
  return nullptr;
}

bool Table::HasColumn(const std::string& name) const { return FindSlot(name) != nullptr; }

bool Table::IsTextColumn(const std::string& name) const {
  const Slot* slot = FindSlot(name);
  return slot != nullptr && slot->text;
}

Eigen::Index Table::NumericIndex(const std::string& name) const {
  const Slot* slot = FindSlot(name);
  if (slot == nullptr) {
    std::string known;
    for (const auto& n : names_) known += (known.empty() ? "" : ", ") + n;
    throw InputError(source_ + ": no column '" + name + "' (columns: " + known + ")");
  }
  if (slot->text) {
    throw InputError(source_ + ": column '" + name + "' is text, expected a numeric column");
  }
  return slot->index;
}

Eigen::Ref<const Eigen::VectorXd> Table::Column(const std::string& name) const {
  return numeric_.col(NumericIndex(name));
}

Eigen::Ref<Eigen::VectorXd> Table::MutableColumn(const std::string& name) {
  return numeric_.col(NumericIndex(name));
}

const std::vector<std::string>& Table::TextColumn(const std::string& name) const {
  const Slot* slot = FindSlot(name);
  if (slot == nullptr) throw InputError(source_ + ": no column '" + name + "'");
  if (!slot->text) {
    throw InputError(source_ + ": column '" + name + "' is numeric, expected a text column");
  }
  return text_[static_cast<std::size_t>(slot->index)];
}

void Table::CheckRowCount(Eigen::Index rows, const std::string& name) const {
  if (HasColumn(name)) throw InputError(source_ + ": duplicate column '" + name + "'");
  if (has_columns_ && rows != num_rows_) {
    throw InputError(source_ + ": column '" + name + "' has " + std::to_string(rows) +
                     " rows, the table has " + std::to_string(num_rows_));
  }
}

void Table::AddColumn(const std::string& name, const Eigen::Ref<const Eigen::VectorXd>& values) {
  CheckRowCount(values.size(), name);
  if (!has_columns_) num_rows_ = values.size();
  Eigen::MatrixXd grown(num_rows_, numeric_.cols() + 1);
  if (numeric_.cols() > 0) grown.leftCols(numeric_.cols()) = numeric_;
  grown.col(numeric_.cols()) = values;
  slots_.push_back({false, numeric_.cols()});
  numeric_ = std::move(grown);
  names_.push_back(name);
  has_columns_ = true;
}

void Table::AddTextColumn(const std::string& name, std::vector<std::string> values) {
  CheckRowCount(static_cast<Eigen::Index>(values.size()), name);
  if (!has_columns_) {
    num_rows_ = static_cast<Eigen::Index>(values.size());
    numeric_.resize(num_rows_, 0);
  }
  slots_.push_back({true, static_cast<Eigen::Index>(text_.size())});
  text_.push_back(std::move(values));
  names_.push_back(name);
  has_columns_ = true;
}

Table Table::SelectRows(const std::vector<Eigen::Index>& rows) const {
  Table out;
  out.names_ = names_;
  out.slots_ = slots_;
  out.has_columns_ = has_columns_;
  out.num_rows_ = static_cast<Eigen::Index>(rows.size());
  out.source_ = source_;
  out.comments_ = comments_;
  out.numeric_.resize(out.num_rows_, numeric_.cols());
  out.text_.assign(text_.size(), std::vector<std::string>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Index src = rows[r];
    if (src < 0 || src >= num_rows_) {
      throw InputError(source_ + ": row index " + std::to_string(src) + " out of range [0, " +
                       std::to_string(num_rows_) + ")");
    }
    out.numeric_.row(static_cast<Eigen::Index>(r)) = numeric_.row(src);
    for (std::size_t t = 0; t < text_.size(); ++t) {
      out.text_[t][r] = text_[t][static_cast<std::size_t>(src)];
    }
    if (!source_lines_.empty()) out.source_lines_.push_back(source_lines_[static_cast<std::size_t>(src)]);
  }
  return out;
}

}  // namespace propsense::train
