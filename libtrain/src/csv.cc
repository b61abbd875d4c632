#include "propsense/train/csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "propsense/train/atomic_file.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace {

std::string_view TrimBlanks(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string Where(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line) + ": ";
}

// Splits one line into fields (quotes removed). Returns false with *error set on a bad quote.
bool SplitFields(std::string_view line, std::vector<std::string>* fields, std::string* error) {
  fields->clear();
  std::size_t pos = 0;
  while (true) {
    std::string field;
    // Skip blanks before a possible opening quote.
    std::size_t start = pos;
    while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
    if (start < line.size() && line[start] == '"') {
      std::size_t k = start + 1;
      bool closed = false;
      while (k < line.size()) {
        if (line[k] == '"') {
          if (k + 1 < line.size() && line[k + 1] == '"') {
            field.push_back('"');
            k += 2;
            continue;
          }
          closed = true;
          ++k;
          break;
        }
        field.push_back(line[k++]);
      }
      if (!closed) {
        *error = "field " + std::to_string(fields->size() + 1) + ": unterminated quote";
        return false;
      }
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      if (k < line.size() && line[k] != ',') {
        *error = "field " + std::to_string(fields->size() + 1) +
                 ": unexpected text after closing quote";
        return false;
      }
      fields->push_back(std::move(field));
      if (k >= line.size()) return true;
      pos = k + 1;
      continue;
    }
    const std::size_t comma = line.find(',', pos);
    const std::string_view raw =
        line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    fields->emplace_back(TrimBlanks(raw));
    if (comma == std::string_view::npos) return true;
    pos = comma + 1;
  }
}

bool Contains(const std::vector<std::string>& list, const std::string& name) {
  for (const auto& s : list) {
    if (s == name) return true;
  }
  return false;
}

}  // namespace

bool CsvReadOptions::IsValid(std::string* error) const {
  if (max_line_length == 0) {
    if (error) *error = "CsvReadOptions.max_line_length must be > 0";
    return false;
  }
  return true;
}

bool ParseDouble(std::string_view field, double* value) {
  field = TrimBlanks(field);
  if (field.empty()) return false;
  // from_chars rejects a leading '+'; accept it as users' files often carry one.
  if (field.front() == '+') {
    field.remove_prefix(1);
    if (field.empty() || field.front() == '+' || field.front() == '-') return false;
  }
  const char* first = field.data();
  const char* last = field.data() + field.size();
  const auto result = std::from_chars(first, last, *value, std::chars_format::general);
  return result.ec == std::errc() && result.ptr == last;
}

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

Table ParseCsv(std::string_view text, const std::string& source_name,
               const CsvReadOptions& options) {
  std::string option_error;
  if (!options.IsValid(&option_error)) throw InputError(option_error);
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text.remove_prefix(3);  // UTF-8 byte-order mark, as spreadsheet programs write it
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) throw InputError(source_name + ": empty file, expected a header row");

  std::vector<std::string> header;
  std::vector<bool> is_text;
  std::vector<std::vector<double>> numbers;
  std::vector<std::vector<std::string>> strings;
  std::vector<std::size_t> numeric_slot;  // header column -> index in numbers/strings
  std::vector<std::size_t> lines;
  std::vector<std::string> comments;
  std::vector<std::string> fields;
  std::string split_error;

  std::size_t line_number = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.size() > options.max_line_length) {
      throw InputError(Where(source_name, line_number) + "line of " + std::to_string(line.size()) +
                       " bytes exceeds the limit of " + std::to_string(options.max_line_length));
    }
    if (!line.empty() && line.front() == '#') {
      comments.emplace_back(line.substr(1));
      continue;
    }
    if (TrimBlanks(line).empty()) continue;
    if (line.find('\0') != std::string_view::npos) {
      throw InputError(Where(source_name, line_number) + "NUL byte, expected text");
    }
    if (!SplitFields(line, &fields, &split_error)) {
      throw InputError(Where(source_name, line_number) + split_error);
    }
    if (!have_header) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        const std::string& name = fields[k];
        if (name.empty()) {
          throw InputError(Where(source_name, line_number) + "header column " +
                           std::to_string(k + 1) + " is empty, expected a column name");
        }
        double probe = 0.0;
        if (ParseDouble(name, &probe)) {
          throw InputError(Where(source_name, line_number) + "header column " +
                           std::to_string(k + 1) + " is the number '" + name +
                           "', expected a header row of column names");
        }
        for (std::size_t j = 0; j < k; ++j) {
          if (header[j] == name) {
            throw InputError(Where(source_name, line_number) + "duplicate column '" + name +
                             "' (columns " + std::to_string(j + 1) + " and " +
                             std::to_string(k + 1) + ")");
          }
        }
        header.push_back(name);
        const bool text_column = Contains(options.text_columns, name);
        is_text.push_back(text_column);
        numeric_slot.push_back(text_column ? strings.size() : numbers.size());
        if (text_column) {
          strings.emplace_back();
        } else {
          numbers.emplace_back();
        }
      }
      have_header = true;
      continue;
    }
    if (fields.size() != header.size()) {
      throw InputError(Where(source_name, line_number) + "row has " + std::to_string(fields.size()) +
                       " fields, expected " + std::to_string(header.size()) +
                       " as in the header");
    }
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (is_text[k]) {
        strings[numeric_slot[k]].push_back(fields[k]);
        continue;
      }
      double value = 0.0;
      if (!ParseDouble(fields[k], &value)) {
        throw InputError(Where(source_name, line_number) + "column '" + header[k] + "' (" +
                         std::to_string(k + 1) + "): '" + fields[k] +
                         "' is not a number, expected a decimal number such as 1.25e3");
      }
      if (!std::isfinite(value) && !options.allow_non_finite) {
        throw InputError(Where(source_name, line_number) + "column '" + header[k] + "' (" +
                         std::to_string(k + 1) + "): '" + fields[k] +
                         "' is not finite, expected a finite number");
      }
      numbers[numeric_slot[k]].push_back(value);
    }
    lines.push_back(line_number);
  }
  if (!have_header) throw InputError(source_name + ": no header row (file holds only comments)");
  for (const auto& required : options.required_columns) {
    if (!Contains(header, required)) {
      throw InputError(source_name + ": missing column '" + required + "'");
    }
  }

  const Eigen::Index rows = static_cast<Eigen::Index>(lines.size());
  Table table;
  // Build numeric columns in one matrix, then text columns, preserving file order of names.
  std::vector<std::string> numeric_names;
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (!is_text[k]) numeric_names.push_back(header[k]);
  }
  if (std::all_of(is_text.begin(), is_text.end(), [](bool t) { return !t; })) {
    Eigen::MatrixXd values(rows, static_cast<Eigen::Index>(numbers.size()));
    for (std::size_t c = 0; c < numbers.size(); ++c) {
      values.col(static_cast<Eigen::Index>(c)) =
          Eigen::Map<const Eigen::VectorXd>(numbers[c].data(), rows);
    }
    table = Table(std::move(numeric_names), std::move(values));
  } else {
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (is_text[k]) {
        table.AddTextColumn(header[k], std::move(strings[numeric_slot[k]]));
      } else {
        table.AddColumn(header[k],
                        Eigen::Map<const Eigen::VectorXd>(numbers[numeric_slot[k]].data(), rows));
      }
    }
  }
  table.set_source(source_name);
  table.set_source_lines(std::move(lines));
  table.comments() = std::move(comments);
  return table;
}

Table ReadCsv(const std::string& path, const CsvReadOptions& options) {
  return ParseCsv(ReadFileToString(path), path, options);
}

std::string FormatCsv(const Table& table, const CsvWriteOptions& options) {
  std::string out;
  if (options.write_comments) {
    for (const auto& c : table.comments()) {
      out += '#';
      out += c;
      out += '\n';
    }
  }
  const auto& names = table.column_names();
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"#") == std::string::npos && s == std::string(TrimBlanks(s))) return s;
    std::string q = "\"";
    for (char ch : s) {
      if (ch == '"') q += '"';
      q += ch;
    }
    return q + "\"";
  };
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) out += ',';
    out += quoted(names[k]);
  }
  out += '\n';
  std::vector<const std::vector<std::string>*> text(names.size(), nullptr);
  std::vector<Eigen::Index> index(names.size(), 0);
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (table.IsTextColumn(names[k])) {
      text[k] = &table.TextColumn(names[k]);
    } else {
      index[k] = table.NumericIndex(names[k]);
    }
  }
  const Eigen::MatrixXd& values = table.numeric();
  for (Eigen::Index r = 0; r < table.num_rows(); ++r) {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (k) out += ',';
      if (text[k] != nullptr) {
        out += quoted((*text[k])[static_cast<std::size_t>(r)]);
      } else {
        out += FormatDouble(values(r, index[k]));
      }
    }
    out += '\n';
  }
  return out;
}

void WriteCsv(const std::string& path, const Table& table, const CsvWriteOptions& options) {
  WriteFileAtomically(path, FormatCsv(table, options));
}

}  // namespace propsense::train
