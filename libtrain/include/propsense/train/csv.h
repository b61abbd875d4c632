#pragma once
// Strict, locale-independent CSV for numeric tables.
//   - first non-comment, non-blank line is the header; ',' separates fields;
//   - lines starting with '#' are comments (kept in Table::comments());
//   - CRLF line ends and a leading UTF-8 byte-order mark are accepted;
//   - fields may be double-quoted ("" escapes a quote); no embedded newlines;
//   - numbers are parsed with std::from_chars, so the result never depends on the locale;
//   - every error names the file, the line, the column and what was expected.
// Writing uses the shortest representation that reads back to the same double, and goes
// through a temporary file that is renamed into place.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "propsense/train/table.h"

namespace propsense::train {

struct CsvReadOptions {
  // Columns kept as text instead of numbers (missing ones are fine).
  std::vector<std::string> text_columns = {"split"};
  // Columns that must be present; a missing one is an error naming it.
  std::vector<std::string> required_columns;
  bool allow_non_finite = false;          // accept nan/inf fields
  std::size_t max_line_length = 1 << 20;  // bytes; longer lines are an error
  bool IsValid(std::string* error) const;
};

// Throws InputError with "<source>:<line>: column '<name>' (<k>): expected ..." messages.
Table ReadCsv(const std::string& path, const CsvReadOptions& options = {});
Table ParseCsv(std::string_view text, const std::string& source_name,
               const CsvReadOptions& options = {});

struct CsvWriteOptions {
  bool write_comments = true;
};
std::string FormatCsv(const Table& table, const CsvWriteOptions& options = {});
// Atomic: writes "<path>.tmp.<pid>" in the same folder, then renames it over path.
void WriteCsv(const std::string& path, const Table& table, const CsvWriteOptions& options = {});

// Shortest decimal string that parses back to exactly `value` ("nan", "inf", "-inf" for
// non-finite values).
std::string FormatDouble(double value);
// Strict parse of a whole field; returns false if the field is not exactly one number.
bool ParseDouble(std::string_view field, double* value);

}  // namespace propsense::train
