#include "propsense/train/csv.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>
#include <unordered_map>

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
// The strings of *fields are reused from line to line (no allocation once they are long enough).
bool SplitFields(std::string_view line, std::vector<std::string>* fields, std::string* error) {
  std::size_t count = 0;
  auto next_field = [fields, &count]() -> std::string& {
    if (count == fields->size()) fields->emplace_back();
    std::string& field = (*fields)[count++];
    field.clear();
    return field;
  };
  std::size_t pos = 0;
  while (true) {
    // Skip blanks before a possible opening quote.
    std::size_t start = pos;
    while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
    if (start < line.size() && line[start] == '"') {
      std::string& field = next_field();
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
        *error = "field " + std::to_string(count) + ": unterminated quote";
        return false;
      }
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
      if (k < line.size() && line[k] != ',') {
        *error = "field " + std::to_string(count) + ": unexpected text after closing quote";
        return false;
      }
      if (k >= line.size()) break;
      pos = k + 1;
      continue;
    }
    const std::size_t comma = line.find(',', pos);
    const std::string_view raw =
        line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos);
    next_field().assign(TrimBlanks(raw));
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  fields->resize(count);
  return true;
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

bool IsOutOfRangeNumber(std::string_view field) {
  field = TrimBlanks(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty() || field.front() == '+') return false;
  double value = 0.0;
  const char* last = field.data() + field.size();
  const auto result = std::from_chars(field.data(), last, value, std::chars_format::general);
  return result.ec == std::errc::result_out_of_range && result.ptr == last;
}

namespace {

// Base-10 order of the leading nonzero digit of a decimal number ("0.00123e-5" -> -8), saturated;
// only its sign is used, for a number out of a double's range (|order| > 300).
long long DecimalOrder(std::string_view field) {
  field = TrimBlanks(field);
  if (!field.empty() && (field.front() == '+' || field.front() == '-')) field.remove_prefix(1);
  long long integer_digits = 0, leading_zeros = 0;
  bool point = false, nonzero = false;
  std::size_t i = 0;
  for (; i < field.size(); ++i) {
    const char c = field[i];
    if (c == '.') {
      point = true;
    } else if (c >= '0' && c <= '9') {
      if (!point) ++integer_digits;
      if (!nonzero && c == '0') ++leading_zeros;
      if (c != '0') nonzero = true;
    } else {
      break;
    }
  }
  long long exponent = 0;
  if (i < field.size() && (field[i] == 'e' || field[i] == 'E')) {
    std::string_view e = field.substr(i + 1);
    const bool negative = !e.empty() && e.front() == '-';
    if (!e.empty() && (e.front() == '-' || e.front() == '+')) e.remove_prefix(1);
    for (char c : e) {
      if (c < '0' || c > '9') break;
      exponent = std::min<long long>(exponent * 10 + (c - '0'), 1000000000LL);
    }
    if (negative) exponent = -exponent;
  }
  return integer_digits - 1 - leading_zeros + exponent;
}

}  // namespace

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

namespace {

bool HasByteOrderMark(std::string_view text) {
  return text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
         static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF;
}

// The line rules shared by ParseCsv and CsvChunkReader: one call per line of the file (without
// its '\n'), in order. Collects the header, the comments and the rows since the last Take.
class LineParser {
 public:
  LineParser(std::string source, const CsvReadOptions& options)
      : source_(std::move(source)), options_(options) {}

  bool have_header() const { return have_header_; }
  const std::vector<std::string>& header() const { return header_; }
  std::size_t line_number() const { return line_number_; }
  std::size_t num_rows() const { return lines_.size(); }
  std::vector<std::string>& comments() { return comments_; }

  // A line longer than the limit, reported before it is even read whole (streaming reader).
  [[noreturn]] void FailOverlong(std::size_t line_number, const std::string& length) const {
    throw InputError(Where(source_, line_number) + "line of " + length +
                     " bytes exceeds the limit of " + std::to_string(options_.max_line_length));
  }

  // A carriage return inside a line: the file ends lines with CR alone (old Mac) or mixes
  // line endings; said as such instead of as a wrong field count.
  [[noreturn]] void FailLineEndings(std::size_t line_number) const {
    throw InputError(Where(source_, line_number) +
                     "carriage return inside a line: line endings are CR-only or mixed, expected "
                     "LF or CRLF line endings throughout");
  }

  void Feed(std::string_view line) {
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find('\r') != std::string_view::npos) FailLineEndings(line_number_);
    if (line.size() > options_.max_line_length) {
      FailOverlong(line_number_, std::to_string(line.size()));
    }
    if (!line.empty() && line.front() == '#') {
      comments_.emplace_back(line.substr(1));
      return;
    }
    if (TrimBlanks(line).empty()) return;
    if (line.find('\0') != std::string_view::npos) {
      throw InputError(Where(source_, line_number_) + "NUL byte, expected text");
    }
    if (!SplitFields(line, &fields_, &split_error_)) {
      throw InputError(Where(source_, line_number_) + split_error_);
    }
    if (!have_header_) {
      Header();
      return;
    }
    Record();
  }

  void CheckRequiredColumns() const {
    for (const auto& required : options_.required_columns) {
      if (!Contains(header_, required)) {
        throw InputError(source_ + ": missing column '" + required + "'");
      }
    }
  }

  // The rows collected since the last call as a Table (header columns in file order), with
  // their source lines and the comments collected; the row buffers keep their capacity.
  void Take(Table* out) {
    const Eigen::Index rows = static_cast<Eigen::Index>(lines_.size());
    Table table;
    std::vector<std::string> numeric_names;
    for (std::size_t k = 0; k < header_.size(); ++k) {
      if (!is_text_[k]) numeric_names.push_back(header_[k]);
    }
    if (std::all_of(is_text_.begin(), is_text_.end(), [](bool t) { return !t; })) {
      Eigen::MatrixXd values(rows, static_cast<Eigen::Index>(numbers_.size()));
      for (std::size_t c = 0; c < numbers_.size(); ++c) {
        values.col(static_cast<Eigen::Index>(c)) =
            Eigen::Map<const Eigen::VectorXd>(numbers_[c].data(), rows);
      }
      table = Table(std::move(numeric_names), std::move(values));
    } else {
      for (std::size_t k = 0; k < header_.size(); ++k) {
        if (is_text_[k]) {
          table.AddTextColumn(header_[k], std::move(strings_[slot_[k]]));
          strings_[slot_[k]].clear();
        } else {
          table.AddColumn(header_[k],
                          Eigen::Map<const Eigen::VectorXd>(numbers_[slot_[k]].data(), rows));
        }
      }
    }
    table.set_source(source_);
    table.set_source_lines(lines_);
    table.comments() = std::move(comments_);
    comments_.clear();
    lines_.clear();
    for (auto& column : numbers_) column.clear();
    *out = std::move(table);
  }

 private:
  void Header() {
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      const std::string& name = fields_[k];
      if (name.empty()) {
        throw InputError(Where(source_, line_number_) + "header column " + std::to_string(k + 1) +
                         " is empty, expected a column name");
      }
      double probe = 0.0;
      if (ParseDouble(name, &probe)) {
        throw InputError(Where(source_, line_number_) + "header column " + std::to_string(k + 1) +
                         " is the number '" + name + "', expected a header row of column names");
      }
      // A hash of the names seen so far: linear in the header, not quadratic.
      const auto [seen, inserted] = column_of_name_.emplace(name, k);
      if (!inserted) {
        throw InputError(Where(source_, line_number_) + "duplicate column '" + name +
                         "' (columns " + std::to_string(seen->second + 1) + " and " +
                         std::to_string(k + 1) + ")");
      }
      header_.push_back(name);
      const bool text_column = Contains(options_.text_columns, name);
      is_text_.push_back(text_column);
      slot_.push_back(text_column ? strings_.size() : numbers_.size());
      if (text_column) {
        strings_.emplace_back();
      } else {
        numbers_.emplace_back();
      }
    }
    have_header_ = true;
  }

  void Record() {
    if (fields_.size() != header_.size()) {
      throw InputError(Where(source_, line_number_) + "row has " + std::to_string(fields_.size()) +
                       " fields, expected " + std::to_string(header_.size()) +
                       " as in the header");
    }
    for (std::size_t k = 0; k < fields_.size(); ++k) {
      if (is_text_[k]) {
        strings_[slot_[k]].push_back(fields_[k]);
        continue;
      }
      double value = 0.0;
      if (!ParseDouble(fields_[k], &value)) {
        if (IsOutOfRangeNumber(fields_[k])) {
          // Underflow policy: a number too small for a double (it would read as 0; subnormals
          // down to 4.9406564584124654e-324 are kept) is refused like one too large, since
          // reading it silently as 0 changes the value.
          throw InputError(Where(source_, line_number_) + "column '" + header_[k] + "' (" +
                           std::to_string(k + 1) + "): '" + fields_[k] + "' is out of range, " +
                           (DecimalOrder(fields_[k]) < 0
                                ? "too small for a double (it would read as 0): expected 0 or a "
                                  "magnitude of at least 4.9406564584124654e-324"
                                : "too large for a double: expected a magnitude of at most "
                                  "1.7976931348623157e308"));
        }
        throw InputError(Where(source_, line_number_) + "column '" + header_[k] + "' (" +
                         std::to_string(k + 1) + "): '" + fields_[k] +
                         "' is not a number, expected a decimal number such as 1.25e3");
      }
      if (!std::isfinite(value) && !options_.allow_non_finite) {
        throw InputError(Where(source_, line_number_) + "column '" + header_[k] + "' (" +
                         std::to_string(k + 1) + "): '" + fields_[k] +
                         "' is not finite, expected a finite number");
      }
      numbers_[slot_[k]].push_back(value);
    }
    lines_.push_back(line_number_);
  }

  std::string source_;
  CsvReadOptions options_;
  std::vector<std::string> header_;
  std::unordered_map<std::string, std::size_t> column_of_name_;
  std::vector<bool> is_text_;
  std::vector<std::size_t> slot_;  // header column -> index in numbers_ / strings_
  std::vector<std::vector<double>> numbers_;
  std::vector<std::vector<std::string>> strings_;
  std::vector<std::size_t> lines_;
  std::vector<std::string> comments_;
  std::vector<std::string> fields_;
  std::string split_error_;
  std::size_t line_number_ = 0;
  bool have_header_ = false;
};

}  // namespace

Table ParseCsv(std::string_view text, const std::string& source_name,
               const CsvReadOptions& options) {
  std::string option_error;
  if (!options.IsValid(&option_error)) throw InputError(option_error);
  if (HasByteOrderMark(text)) text.remove_prefix(3);  // as spreadsheet programs write it
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw InputError(source_name + ": empty file, expected a header row");
  }
  LineParser parser(source_name, options);
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    parser.Feed(text.substr(pos, end - pos));
    pos = end + 1;
  }
  if (!parser.have_header()) {
    throw InputError(source_name + ": no header row (file holds only comments)");
  }
  parser.CheckRequiredColumns();
  Table table;
  parser.Take(&table);
  return table;
}

Table ReadCsv(const std::string& path, const CsvReadOptions& options) {
  return ParseCsv(ReadFileToString(path), path, options);
}

bool CsvChunkOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (max_rows < 1) return fail("CsvChunkOptions.max_rows must be >= 1, got " + std::to_string(max_rows));
  if (max_chunk_bytes == 0) return fail("CsvChunkOptions.max_chunk_bytes must be > 0");
  if (read_block_bytes == 0) return fail("CsvChunkOptions.read_block_bytes must be > 0");
  return true;
}

struct CsvChunkReader::Impl {
  Impl(const std::string& path, const CsvReadOptions& read, const CsvChunkOptions& chunk)
      : path_(path), read_options_(read), chunk_(chunk), parser_(path, read) {}
  ~Impl() {
    if (file_ != nullptr) std::fclose(file_);
  }

  // The next line (without '\n') in *line, valid until the next call; false at the end.
  bool NextLine(std::string_view* line) {
    while (true) {
      const std::size_t newline = buffer_.find('\n', pos_);
      if (newline != std::string::npos) {
        *line = std::string_view(buffer_).substr(pos_, newline - pos_);
        bytes_consumed_ += newline + 1 - pos_;
        pos_ = newline + 1;
        return true;
      }
      if (eof_) {
        if (pos_ >= buffer_.size()) return false;
        *line = std::string_view(buffer_).substr(pos_);
        bytes_consumed_ += buffer_.size() - pos_;
        pos_ = buffer_.size();
        return true;
      }
      // No line end in the buffer: the line is unfinished. Bound it before reading more
      // (+1 for a '\r' that the parser strips).
      if (buffer_.size() - pos_ > read_options_.max_line_length + 1) {
        const std::size_t cr = buffer_.find('\r', pos_);
        if (cr != std::string::npos && cr + 1 < buffer_.size()) {
          parser_.FailLineEndings(parser_.line_number() + 1);
        }
        parser_.FailOverlong(parser_.line_number() + 1,
                             "more than " + std::to_string(read_options_.max_line_length + 1));
      }
      buffer_.erase(0, pos_);
      pos_ = 0;
      const std::size_t old = buffer_.size();
      buffer_.resize(old + chunk_.read_block_bytes);
      const std::size_t got = std::fread(buffer_.data() + old, 1, chunk_.read_block_bytes, file_);
      buffer_.resize(old + got);
      bytes_read_ += got;
      if (std::ferror(file_)) throw InputError(path_ + ": read error");
      if (got == 0 || std::feof(file_)) eof_ = true;
      if (first_block_) {
        first_block_ = false;
        if (HasByteOrderMark(buffer_)) {
          buffer_.erase(0, 3);
          bytes_consumed_ += 3;
        }
      }
    }
  }

  std::string path_;
  CsvReadOptions read_options_;
  CsvChunkOptions chunk_;
  LineParser parser_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  std::size_t pos_ = 0;
  bool eof_ = false;
  bool first_block_ = true;
  std::uint64_t bytes_read_ = 0;
  std::uint64_t bytes_consumed_ = 0;
  std::uint64_t file_size_ = 0;
  Eigen::Index rows_read_ = 0;
  std::vector<std::string> header_comments_;
};

CsvChunkReader::CsvChunkReader(const std::string& path, const CsvReadOptions& options,
                               const CsvChunkOptions& chunk) {
  std::string error;
  if (!options.IsValid(&error) || !chunk.IsValid(&error)) throw InputError(error);
  impl_ = std::make_unique<Impl>(path, options, chunk);
  // Regular files only (no blocking on a FIFO, no endless device); no size limit, as the
  // reader's memory is bounded by the chunk, not the file.
  const int fd = OpenRegularFileForReading(path, std::numeric_limits<std::uint64_t>::max(),
                                           &impl_->file_size_);
  impl_->file_ = ::fdopen(fd, "rb");
  if (impl_->file_ == nullptr) {
    ::close(fd);
    throw InputError(path + ": cannot open file for reading");
  }
  bool blank_only = true;  // as ParseCsv: only spaces, tabs and line ends so far
  std::string_view line;
  while (!impl_->parser_.have_header() && impl_->NextLine(&line)) {
    if (blank_only && line.find_first_not_of(" \t\r") != std::string_view::npos) blank_only = false;
    impl_->parser_.Feed(line);
  }
  if (!impl_->parser_.have_header()) {
    throw InputError(path + (blank_only ? ": empty file, expected a header row"
                                        : ": no header row (file holds only comments)"));
  }
  impl_->parser_.CheckRequiredColumns();
  impl_->header_comments_ = std::move(impl_->parser_.comments());
  impl_->parser_.comments().clear();
}

CsvChunkReader::~CsvChunkReader() = default;

const std::vector<std::string>& CsvChunkReader::column_names() const {
  return impl_->parser_.header();
}
const std::vector<std::string>& CsvChunkReader::header_comments() const {
  return impl_->header_comments_;
}
std::uint64_t CsvChunkReader::bytes_read() const { return impl_->bytes_consumed_; }
std::uint64_t CsvChunkReader::file_size() const { return impl_->file_size_; }
Eigen::Index CsvChunkReader::rows_read() const { return impl_->rows_read_; }

bool CsvChunkReader::Next(Table* chunk) {
  Impl& m = *impl_;
  const std::uint64_t chunk_start = m.bytes_consumed_;
  std::string_view line;
  // The byte bound applies once the chunk has a row, so comment-only stretches do not end it.
  while (static_cast<Eigen::Index>(m.parser_.num_rows()) < m.chunk_.max_rows &&
         (m.parser_.num_rows() == 0 ||
          m.bytes_consumed_ - chunk_start < m.chunk_.max_chunk_bytes) &&
         m.NextLine(&line)) {
    m.parser_.Feed(line);
  }
  m.parser_.Take(chunk);
  m.rows_read_ += chunk->num_rows();
  return chunk->num_rows() > 0;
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
