#include "propsense/train/csv.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <clocale>
#include <limits>
#include <locale>
#include <random>
#include <sstream>
#include <vector>

#include "propsense/train/atomic_file.h"
#include "propsense/train/error.h"

namespace propsense::train {
namespace {

// Runs ParseCsv and returns the InputError message ("" if it parsed).
std::string ParseError(const std::string& text, const CsvReadOptions& options = {}) {
  try {
    ParseCsv(text, "trial.csv", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, ReadsHeaderCommentsAndNumbers) {
  const Table t = ParseCsv("# towing tank\nship_speed_mps,hull_resistance_n\n1.5,2e3\n-2,+3.25\n",
                           "t.csv");
  ASSERT_EQ(t.num_rows(), 2);
  EXPECT_EQ(t.column_names(), (std::vector<std::string>{"ship_speed_mps", "hull_resistance_n"}));
  EXPECT_DOUBLE_EQ(t.Column("ship_speed_mps")(1), -2.0);
  EXPECT_DOUBLE_EQ(t.Column("hull_resistance_n")(0), 2000.0);
  EXPECT_DOUBLE_EQ(t.Column("hull_resistance_n")(1), 3.25);
  ASSERT_EQ(t.comments().size(), 1u);
  EXPECT_EQ(t.comments()[0], " towing tank");
  EXPECT_EQ(t.source_lines(), (std::vector<std::size_t>{3, 4}));
}

TEST(Csv, AcceptsCrlfLineEndsAndByteOrderMark) {
  const Table t = ParseCsv("\xEF\xBB\xBF" "a,b\r\n1,2\r\n3,4\r\n", "bom.csv");
  ASSERT_EQ(t.num_rows(), 2);
  EXPECT_EQ(t.column_names()[0], "a");
  EXPECT_DOUBLE_EQ(t.Column("b")(1), 4.0);
}

TEST(Csv, KeepsSplitColumnAsText) {
  const Table t = ParseCsv("x,split,y\n1,train,2\n3,test,4\n", "s.csv");
  EXPECT_TRUE(t.IsTextColumn("split"));
  EXPECT_EQ(t.TextColumn("split")[1], "test");
  EXPECT_DOUBLE_EQ(t.Column("y")(1), 4.0);
  EXPECT_EQ(FormatCsv(t), "x,split,y\n1,train,2\n3,test,4\n");
}

TEST(Csv, RejectsEmptyFile) {
  EXPECT_NE(ParseError("").find("trial.csv: empty file"), std::string::npos);
  EXPECT_NE(ParseError("  \n\n").find("empty file"), std::string::npos);
}

TEST(Csv, RejectsFileWithOnlyComments) {
  EXPECT_NE(ParseError("# nothing\n").find("no header row"), std::string::npos);
}

TEST(Csv, RejectsNumericHeader) {
  const std::string e = ParseError("1.0,2.0\n3,4\n");
  EXPECT_NE(e.find("trial.csv:1: header column 1 is the number"), std::string::npos) << e;
}

TEST(Csv, RejectsDuplicateColumn) {
  const std::string e = ParseError("a,b,a\n1,2,3\n");
  EXPECT_NE(e.find("duplicate column 'a' (columns 1 and 3)"), std::string::npos) << e;
}

TEST(Csv, RejectsEmptyColumnName) {
  EXPECT_NE(ParseError("a,,c\n1,2,3\n").find("header column 2 is empty"), std::string::npos);
}

TEST(Csv, RejectsMissingRequiredColumn) {
  CsvReadOptions options;
  options.required_columns = {"shaft_speed_rps"};
  const std::string e = ParseError("a,b\n1,2\n", options);
  EXPECT_NE(e.find("missing column 'shaft_speed_rps'"), std::string::npos) << e;
}

TEST(Csv, RejectsRaggedRowNamingLine) {
  const std::string e = ParseError("a,b\n1,2\n# note\n3\n");
  EXPECT_NE(e.find("trial.csv:4: row has 1 fields, expected 2"), std::string::npos) << e;
}

TEST(Csv, RejectsNonNumericFieldNamingLineAndColumn) {
  const std::string e = ParseError("a,b\n1,2\n3,4.5x\n");
  EXPECT_NE(e.find("trial.csv:3: column 'b' (2): '4.5x' is not a number"), std::string::npos) << e;
  EXPECT_NE(ParseError("a,b\n1,\n").find("column 'b' (2): '' is not a number"), std::string::npos);
  EXPECT_NE(ParseError("a\n1,5\n").find("row has 2 fields"), std::string::npos);
  EXPECT_NE(ParseError("a\n+-1\n").find("is not a number"), std::string::npos);
}

TEST(Csv, RejectsNonFiniteUnlessAllowed) {
  EXPECT_NE(ParseError("a\nnan\n").find("column 'a' (1): 'nan' is not finite"), std::string::npos);
  EXPECT_NE(ParseError("a\n-inf\n").find("not finite"), std::string::npos);
  CsvReadOptions options;
  options.allow_non_finite = true;
  const Table t = ParseCsv("a\nnan\ninf\n", "t.csv", options);
  EXPECT_TRUE(std::isnan(t.Column("a")(0)));
  EXPECT_TRUE(std::isinf(t.Column("a")(1)));
}

TEST(Csv, RejectsOverlongLine) {
  CsvReadOptions options;
  options.max_line_length = 16;
  const std::string e = ParseError("a\n" + std::string(40, '1') + "\n", options);
  EXPECT_NE(e.find("trial.csv:2: line of 40 bytes exceeds the limit of 16"), std::string::npos) << e;
}

TEST(Csv, RejectsUnterminatedQuote) {
  EXPECT_NE(ParseError("\"a,b\n1\n").find("unterminated quote"), std::string::npos);
}

TEST(Csv, ParsesQuotedHeaderFields) {
  const Table t = ParseCsv("\"x, m\",\"say \"\"hi\"\"\"\n1,2\n", "q.csv");
  EXPECT_EQ(t.column_names()[0], "x, m");
  EXPECT_EQ(t.column_names()[1], "say \"hi\"");
  EXPECT_EQ(FormatCsv(t), "\"x, m\",\"say \"\"hi\"\"\"\n1,2\n");
}

// A numpunct facet with a decimal comma and a thousands dot: always constructible, unlike a named
// C locale such as de_DE.UTF-8, which a build machine may not have installed.
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

TEST(Csv, ReadingAndWritingIgnoreTheGlobalLocale) {
  // Under a comma-decimal global C++ locale a stream-based reader would stop "1.5" at the dot and
  // a stream-based writer would print "1,5" (a field separator in CSV).
  const std::locale saved = std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  std::ostringstream probe;
  probe.imbue(std::locale());
  probe << 1.5;
  const std::string probed = probe.str();
  const Table t = ParseCsv("a,b\n1.5,1234.25\n", "t.csv");
  const std::string written = FormatCsv(Table({"a"}, Eigen::MatrixXd::Constant(1, 1, 1234.5)));
  std::locale::global(saved);
  ASSERT_EQ(probed, "1,5") << "the comma-decimal locale did not take effect";
  EXPECT_DOUBLE_EQ(t.Column("a")(0), 1.5);
  EXPECT_DOUBLE_EQ(t.Column("b")(0), 1234.25);
  EXPECT_EQ(written, "a\n1234.5\n");
}

TEST(Csv, ParsingIgnoresTheCLocaleWhereACommaLocaleIsInstalled) {
  // The C library's LC_NUMERIC (what strtod and printf follow): only testable where a
  // comma-decimal locale is installed; the skip says so in the log.
  const char* previous = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = previous ? previous : "C";
  const char* found = nullptr;
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"}) {
    if (std::setlocale(LC_NUMERIC, name) != nullptr) {
      found = name;
      break;
    }
  }
  if (found == nullptr) {
    std::setlocale(LC_NUMERIC, saved.c_str());
    GTEST_SKIP() << "no comma-decimal C locale installed (tried de_DE, fr_FR, nl_NL)";
  }
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.1f", 1.5);
  const std::string printed = buffer;
  const Table t = ParseCsv("a\n1.5\n", "t.csv");
  const std::string written = FormatCsv(Table({"a"}, Eigen::MatrixXd::Constant(1, 1, 0.25)));
  std::setlocale(LC_NUMERIC, saved.c_str());
  ASSERT_EQ(printed, "1,5") << found << " did not set a decimal comma";
  EXPECT_DOUBLE_EQ(t.Column("a")(0), 1.5);
  EXPECT_EQ(written, "a\n0.25\n");
}

TEST(Csv, RoundTripIsBitExact) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd values(200, 3);
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    values(r, 0) = uniform(rng) * std::pow(10.0, static_cast<double>(r % 40) - 20.0);
    values(r, 1) = std::nextafter(1.0, 2.0) + static_cast<double>(r);
    values(r, 2) = r == 0 ? std::numeric_limits<double>::denorm_min()
                          : (r == 1 ? std::numeric_limits<double>::max() : -0.1 * r);
  }
  const Table original({"a", "b", "c"}, values);
  const Table back = ParseCsv(FormatCsv(original), "round.csv");
  ASSERT_EQ(back.num_rows(), original.num_rows());
  for (Eigen::Index c = 0; c < 3; ++c) {
    for (Eigen::Index r = 0; r < values.rows(); ++r) {
      EXPECT_EQ(back.numeric()(r, c), values(r, c)) << "row " << r << " col " << c;
    }
  }
}

TEST(Csv, FormatDoubleIsShortestRoundTrip) {
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(1e300), "1e+300");
  EXPECT_EQ(FormatDouble(-2.5), "-2.5");
  double v = 0;
  ASSERT_TRUE(ParseDouble(FormatDouble(1.0 / 3.0), &v));
  EXPECT_EQ(v, 1.0 / 3.0);
}

std::filesystem::path UniqueTestDir() {
  // Per process and per test, so two builds testing at once never share a folder.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("propsense_csv_test_" + std::to_string(::getpid()) + "_" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::string> FileNames(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Csv, WriteIsAtomicAndLeavesNoTemporary) {
  const auto dir = UniqueTestDir();
  const std::string path = (dir / "out.csv").string();
  WriteCsv(path, Table({"a"}, Eigen::MatrixXd::Constant(2, 1, 7.0)));
  WriteCsv(path, Table({"a"}, Eigen::MatrixXd::Constant(2, 1, 8.0)));  // replaces the old file
  const Table back = ReadCsv(path);
  EXPECT_DOUBLE_EQ(back.Column("a")(1), 8.0);
  EXPECT_EQ(FileNames(dir), std::vector<std::string>({"out.csv"}));
  std::filesystem::remove_all(dir);
}

TEST(Csv, FailedWriteKeepsWhatWasThereAndLeavesNoTemporary) {
  // The target is a non-empty folder, so the final rename must fail (as root too, where
  // permissions would not stop the write); what was there must survive untouched.
  const auto dir = UniqueTestDir();
  const auto target = dir / "out.csv";
  std::filesystem::create_directories(target);
  { std::ofstream(target / "kept.txt") << "old content"; }
  EXPECT_THROW(WriteCsv(target.string(), Table({"a"}, Eigen::MatrixXd::Zero(1, 1))), RunError);
  EXPECT_EQ(FileNames(dir), std::vector<std::string>({"out.csv"}));
  EXPECT_EQ(ReadFileToString((target / "kept.txt").string()), "old content");
  // Where permissions apply (not root), a read-only folder stops the write before the rename and
  // the existing file keeps its content.
  if (::geteuid() != 0) {
    const auto locked = dir / "locked";
    std::filesystem::create_directories(locked);
    WriteCsv((locked / "x.csv").string(), Table({"a"}, Eigen::MatrixXd::Constant(1, 1, 1.0)));
    std::filesystem::permissions(locked, std::filesystem::perms::owner_read |
                                             std::filesystem::perms::owner_exec);
    EXPECT_THROW(WriteCsv((locked / "x.csv").string(), Table({"a"}, Eigen::MatrixXd::Zero(1, 1))),
                 RunError);
    std::filesystem::permissions(locked, std::filesystem::perms::owner_all);
    EXPECT_EQ(ReadFileToString((locked / "x.csv").string()), "a\n1\n");
    EXPECT_EQ(FileNames(locked), std::vector<std::string>({"x.csv"}));
  }
  std::filesystem::remove_all(dir);
}

TEST(Csv, WriteToMissingFolderFailsNamingThePath) {
  try {
    WriteCsv("/nonexistent-propsense-dir/x.csv", Table({"a"}, Eigen::MatrixXd::Zero(1, 1)));
    FAIL() << "expected RunError";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-propsense-dir/x.csv"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists("/nonexistent-propsense-dir"));
}

TEST(Csv, ReadOfMissingFileNamesThePath) {
  try {
    ReadCsv("/nonexistent-propsense.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-propsense.csv"), std::string::npos);
  }
}

// ---- CsvChunkReader: the same rules as ParseCsv, in bounded pieces.

class CsvChunks : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("propsense_csv_chunks_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& text) const {
    const std::string path = (dir_ / "data.csv").string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // Every chunk's rows, numbers, text, source lines, appended.
  struct All {
    Eigen::Index chunks = 0;
    std::vector<std::vector<double>> numbers;
    std::vector<std::string> split;
    std::vector<std::size_t> lines;
    std::vector<std::string> comments;
    Eigen::Index max_chunk_rows = 0;
  };
  static All ReadAll(CsvChunkReader& reader) {
    All all;
    Table chunk;
    while (reader.Next(&chunk)) {
      ++all.chunks;
      all.max_chunk_rows = std::max(all.max_chunk_rows, chunk.num_rows());
      EXPECT_EQ(chunk.column_names(), reader.column_names());
      for (Eigen::Index r = 0; r < chunk.num_rows(); ++r) {
        std::vector<double> row;
        for (const auto& name : chunk.numeric_column_names()) row.push_back(chunk.Column(name)(r));
        all.numbers.push_back(row);
        if (chunk.HasColumn("split")) all.split.push_back(chunk.TextColumn("split")[static_cast<std::size_t>(r)]);
      }
      all.lines.insert(all.lines.end(), chunk.source_lines().begin(), chunk.source_lines().end());
      all.comments.insert(all.comments.end(), chunk.comments().begin(), chunk.comments().end());
    }
    EXPECT_EQ(chunk.num_rows(), 0);
    return all;
  }
  std::filesystem::path dir_;
};

std::string ChunkError(const std::string& path, const CsvReadOptions& options = {},
                       const CsvChunkOptions& chunk = {}) {
  try {
    CsvChunkReader reader(path, options, chunk);
    Table t;
    while (reader.Next(&t)) {
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST_F(CsvChunks, ChunksTogetherAreTheWholeTableOfReadCsv) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  std::string text = "\xEF\xBB\xBF# header comment\r\ntime_s,x_m,split,\"y, n\"\r\n";
  for (int i = 0; i < 157; ++i) {
    if (i % 40 == 5) text += "# a comment inside\n\n";
    text += std::to_string(i) + "," + FormatDouble(u(rng)) + "," + (i % 3 ? "train" : "\"te,st\"") +
            "," + FormatDouble(u(rng) * 1e-7) + (i % 2 ? "\r\n" : "\n");
  }
  text += "157,1.5,train,2";  // last line without a line end
  const std::string path = Write(text);
  const Table whole = ReadCsv(path);
  CsvChunkOptions chunk;
  chunk.max_rows = 10;
  chunk.read_block_bytes = 13;  // lines span reads
  CsvChunkReader reader(path, {}, chunk);
  EXPECT_EQ(reader.header_comments(), std::vector<std::string>{" header comment"});
  const All all = ReadAll(reader);
  EXPECT_EQ(all.chunks, 16);
  EXPECT_EQ(all.max_chunk_rows, 10);
  ASSERT_EQ(static_cast<Eigen::Index>(all.numbers.size()), whole.num_rows());
  for (Eigen::Index r = 0; r < whole.num_rows(); ++r) {
    const auto& row = all.numbers[static_cast<std::size_t>(r)];
    EXPECT_EQ(row[0], whole.Column("time_s")(r));
    EXPECT_EQ(row[1], whole.Column("x_m")(r));
    EXPECT_EQ(row[2], whole.Column("y, n")(r));
  }
  EXPECT_EQ(all.split, whole.TextColumn("split"));
  EXPECT_EQ(all.lines, whole.source_lines());
  EXPECT_EQ(all.comments.size() + 1, whole.comments().size());
  EXPECT_EQ(reader.rows_read(), whole.num_rows());
  EXPECT_EQ(reader.bytes_read(), text.size());
  EXPECT_EQ(reader.file_size(), text.size());
}

TEST_F(CsvChunks, ErrorsNameFileLineAndColumnAsReadCsvDoes) {
  std::string text = "a_m,b_m\n";
  for (int i = 0; i < 30; ++i) text += "1,2\n";
  text += "3,x7\n";  // line 32
  const std::string path = Write(text);
  std::string whole;
  try {
    ReadCsv(path);
  } catch (const InputError& e) {
    whole = e.what();
  }
  CsvChunkOptions chunk;
  chunk.max_rows = 4;
  const std::string streamed = ChunkError(path, {}, chunk);
  EXPECT_NE(streamed.find(path + ":32: column 'b_m' (2): 'x7' is not a number"), std::string::npos)
      << streamed;
  EXPECT_EQ(streamed, whole);
}

TEST_F(CsvChunks, HeaderProblemsAreReportedWhenOpening) {
  EXPECT_NE(ChunkError(Write(" \n\r\n")).find("empty file, expected a header row"), std::string::npos);
  EXPECT_NE(ChunkError(Write("# only\n")).find("no header row"), std::string::npos);
  EXPECT_NE(ChunkError(Write("a,a\n1,2\n")).find(":1: duplicate column 'a'"), std::string::npos);
  CsvReadOptions required;
  required.required_columns = {"time_s"};
  EXPECT_NE(ChunkError(Write("a\n1\n"), required).find("missing column 'time_s'"), std::string::npos);
  EXPECT_NE(ChunkError((dir_ / "absent.csv").string()).find("cannot open"), std::string::npos);
  CsvChunkOptions zero;
  zero.max_rows = 0;
  EXPECT_NE(ChunkError(Write("a\n1\n"), {}, zero).find("max_rows"), std::string::npos);
}

TEST_F(CsvChunks, AnOverlongLineIsRejectedBeforeItIsReadWhole) {
  CsvReadOptions options;
  options.max_line_length = 100;
  CsvChunkOptions chunk;
  chunk.read_block_bytes = 16;
  // 1 MB on one line: the reader stops once the unfinished line passes the limit.
  const std::string e = ChunkError(Write("a\n1\n" + std::string(1 << 20, '7') + "\n"), options, chunk);
  EXPECT_NE(e.find(":3: line of more than 101 bytes exceeds the limit of 100"), std::string::npos) << e;
  // A line just at the limit, with a CRLF end, is fine.
  EXPECT_EQ(ChunkError(Write("a\n" + std::string(100, '7') + "\r\n"), options, chunk), "");
}

TEST_F(CsvChunks, ChunkBytesBoundEndsAChunkEarly) {
  std::string text = "a,b\n";
  for (int i = 0; i < 100; ++i) text += "1000000,2000000\n";  // 16 bytes a line
  CsvChunkOptions chunk;
  chunk.max_chunk_bytes = 64;
  CsvChunkReader reader(Write(text), {}, chunk);
  const All all = ReadAll(reader);
  EXPECT_EQ(all.numbers.size(), 100u);
  EXPECT_EQ(all.max_chunk_rows, 4);
  EXPECT_EQ(all.chunks, 25);
}

TEST_F(CsvChunks, HeaderOnlyFileHasNoChunk) {
  CsvChunkReader reader(Write("a,b\n# nothing\n"));
  Table chunk;
  EXPECT_FALSE(reader.Next(&chunk));
  EXPECT_EQ(reader.column_names(), (std::vector<std::string>{"a", "b"}));
}

// Differential: seeded random files (comments, blank lines, CRLF, quotes, bad fields, ragged
// rows, a missing final line end) read whole and in random chunk and block sizes give the same
// rows, lines and error message.
TEST_F(CsvChunks, RandomFilesReadTheSameWholeAndInChunks) {
  std::mt19937_64 rng(11);
  auto pick = [&rng](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // (an ostringstream: GCC 12 at -O3 warns falsely on chains of std::string += here)
    std::ostringstream out;
    if (pick(5) == 0) out << "\xEF\xBB\xBF";
    if (pick(4) == 0) out << "# lead\n\n";
    out << "a,split,\"c, q\"\n";
    const int rows = pick(40);
    for (int r = 0; r < rows; ++r) {
      const int kind = pick(60);
      if (kind == 0) out << "# note\n";
      if (kind == 1) out << "   \n";
      out << (kind == 2 ? std::string("x1") : FormatDouble(static_cast<double>(pick(1000)) / 7.0)) << ','
          << (kind == 3 ? "\"tr\"\"ain\"" : (pick(2) ? "train" : "test"));
      if (kind != 4) out << ',' << pick(99);
      out << (pick(3) == 0 ? "\r\n" : "\n");
    }
    std::string text = out.str();
    if (pick(3) == 0) text.pop_back();  // no final line end
    const std::string path = Write(text);
    std::string whole_error;
    Table whole;
    try {
      whole = ReadCsv(path);
    } catch (const InputError& e) {
      whole_error = e.what();
    }
    CsvChunkOptions chunk;
    chunk.max_rows = 1 + pick(9);
    chunk.read_block_bytes = 1 + static_cast<std::size_t>(pick(64));
    std::string chunk_error;
    All all;
    try {
      CsvChunkReader reader(path, {}, chunk);
      all = ReadAll(reader);
    } catch (const InputError& e) {
      chunk_error = e.what();
    }
    ASSERT_EQ(chunk_error, whole_error) << "trial " << trial << ":\n" << text;
    if (!whole_error.empty()) {
      ++errors;
      continue;
    }
    ASSERT_EQ(static_cast<Eigen::Index>(all.numbers.size()), whole.num_rows()) << text;
    for (Eigen::Index r = 0; r < whole.num_rows(); ++r) {
      EXPECT_EQ(all.numbers[static_cast<std::size_t>(r)][0], whole.Column("a")(r));
      EXPECT_EQ(all.numbers[static_cast<std::size_t>(r)][1], whole.Column("c, q")(r));
    }
    EXPECT_EQ(all.split, whole.TextColumn("split"));
    EXPECT_EQ(all.lines, whole.source_lines());
  }
  EXPECT_GT(errors, 20);   // bad fields and ragged rows were met ...
  EXPECT_LT(errors, 280);  // ... and so were good files
}

}  // namespace
}  // namespace propsense::train

namespace propsense::train {
namespace {

// Issue 12: a number beyond a double is "out of range", not "not a number".
TEST(Csv, NumberBeyondADoubleIsOutOfRange) {
  EXPECT_EQ(ParseError("a,b\n1,2\n3,1e400\n"),
            "trial.csv:3: column 'b' (2): '1e400' is out of range, too large for a double: "
            "expected a magnitude of at most 1.7976931348623157e308");
  EXPECT_EQ(ParseError("a\n-1e-400\n"),
            "trial.csv:2: column 'a' (1): '-1e-400' is out of range, too small for a double (it "
            "would read as 0): expected 0 or a magnitude of at least 4.9406564584124654e-324");
  EXPECT_NE(ParseError("a\n1e4x\n").find("is not a number"), std::string::npos);
  EXPECT_TRUE(IsOutOfRangeNumber(" +1e999 "));
  EXPECT_FALSE(IsOutOfRangeNumber("1e308"));
  EXPECT_FALSE(IsOutOfRangeNumber("abc"));
}

// CR-only and mixed line endings are said to be line endings, not a field count.
TEST(Csv, CarriageReturnInsideALineIsALineEndingError) {
  EXPECT_EQ(ParseError("a,b\r1,2\r"),
            "trial.csv:1: carriage return inside a line: line endings are CR-only or mixed, "
            "expected LF or CRLF line endings throughout");
  EXPECT_NE(ParseError("a,b\r\n1,2\n3,4\r5,6\n").find("trial.csv:3: carriage return"), std::string::npos);
  EXPECT_EQ(ParseError("a,b\r\n1,2\r\n3,4\n"), "");  // CRLF and LF lines are both line ends
}

// ---- edge classes (issue 16): each with the reader's policy ----

// A NUL byte is never text: refused naming its line, in the header, a field or a line of its own.
TEST(Csv, NulByteIsRefusedNamingItsLine) {
  EXPECT_EQ(ParseError(std::string("a,b\n1,2\0x\n3,4\n", 14)), "trial.csv:2: NUL byte, expected text");
  EXPECT_EQ(ParseError(std::string("a\0,b\n1,2\n", 9)), "trial.csv:1: NUL byte, expected text");
  EXPECT_EQ(ParseError(std::string("a,b\n1,2\n\0\n", 10)), "trial.csv:3: NUL byte, expected text");
}

// A closing quote ends its field: anything before the next comma is refused (RFC 4180 sec. 2,
// rule 7: a quoted field is the whole field), in data and header alike; a quoted number is a
// number.
TEST(Csv, TextAfterAClosingQuoteIsRefused) {
  EXPECT_EQ(ParseError("a,b\n\"1\"x,2\n"), "trial.csv:2: field 1: unexpected text after closing quote");
  EXPECT_EQ(ParseError("\"a\"b,c\n1,2\n"), "trial.csv:1: field 1: unexpected text after closing quote");
  const Table t = ParseCsv("a,b\n\"1.5\",2\n", "trial.csv");
  EXPECT_EQ(t.Column("a")[0], 1.5);
}

// A header without rows is a valid table of zero rows (the columns are known): the reader
// accepts it and each command decides (training needs rows and says so, `csv check` reports 0
// rows). With or without a final line end, and with comments after the header.
TEST(Csv, HeaderOnlyFileIsATableOfZeroRows) {
  for (const char* text : {"a,b\n", "a,b", "a,b\r\n", "a,b\n# no data yet\n\n"}) {
    const Table t = ParseCsv(text, "trial.csv");
    EXPECT_EQ(t.num_rows(), 0) << text;
    EXPECT_EQ(t.column_names(), (std::vector<std::string>{"a", "b"})) << text;
    EXPECT_EQ(t.Column("b").size(), 0) << text;
  }
}

// Underflow policy: a subnormal is kept as its nearest double; a number that would round to 0
// is out of range (it is not 0: reading it as 0 would change it silently), as one that would
// overflow.
TEST(Csv, UnderflowKeepsSubnormalsAndRefusesWhatWouldReadAsZero) {
  const Table t = ParseCsv("a\n1e-310\n4.9406564584124654e-324\n0e-999\n", "trial.csv");
  EXPECT_EQ(t.Column("a")[0], 1e-310);
  EXPECT_EQ(t.Column("a")[1], std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(t.Column("a")[2], 0.0);  // an exact zero in any notation is zero
  for (const char* tiny : {"1e-400", "0.0001e-320", "-2e-330"}) {
    EXPECT_NE(ParseError(std::string("a\n") + tiny + "\n").find("too small for a double"), std::string::npos)
        << tiny;
  }
  EXPECT_NE(ParseError("a\n12345e305\n").find("too large for a double"), std::string::npos);
}

// CR-only line endings (old Mac files) are named as line endings at line 1, not as a field
// count; a CR-only file of one line cannot be told from a header with a stray CR and reads as
// the header.
TEST(Csv, CrOnlyLineEndingsAreNamedAsLineEndings) {
  const std::string message = ParseError("a,b\r1,2\r3,4\r");
  EXPECT_EQ(message,
            "trial.csv:1: carriage return inside a line: line endings are CR-only or mixed, "
            "expected LF or CRLF line endings throughout");
  EXPECT_EQ(message.find("fields"), std::string::npos);
}

// The duplicate-header check is linear: 100 000 names, the duplicate at the end.
TEST(Csv, DuplicateHeaderCheckIsLinear) {
  std::string header;
  for (int k = 0; k < 100000; ++k) {
    header += 'n';
    header += std::to_string(k);
    header += ',';
  }
  header += "n99998\n";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ParseError(header), "trial.csv:1: duplicate column 'n99998' (columns 99999 and 100001)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
}

}  // namespace
}  // namespace propsense::train
