#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/text.hpp>

#include "test_util.hpp"

namespace wallfollow {
namespace {

QTable Sample() {
  QTable q;
  for (int i = 0; i < kNumStates * kNumActions; ++i) q.values[i] = (i - 300) * 1.0 / 7.0;
  return q;
}

std::string CsvError(const std::string& text) {
  try {
    ParseQTableCsv(text, "q.csv", ActionSet{});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(QTable, CsvRoundTripsBitForBit) {
  const QTable q = Sample();
  const QTable back = ParseQTableCsv(QTableToCsv(q, ActionSet{}), "q.csv", ActionSet{});
  EXPECT_EQ(q.values, back.values);
}

TEST(QTable, NpyRoundTripsAndHasTheNumpyHeader) {
  const QTable q = Sample();
  const std::string npy = QTableToNpy(q);
  EXPECT_EQ(npy.substr(1, 5), "NUMPY");
  EXPECT_EQ((npy.size() - 81 * 9 * 8) % 64, 0u);
  EXPECT_NE(npy.find("'shape': (81, 9)"), std::string::npos);
  EXPECT_EQ(ParseQTableNpy(npy, "q.npy").values, q.values);
}

TEST(QTable, CsvRejectsWrongShape) {
  std::string csv = QTableToCsv(Sample(), ActionSet{});
  // Drop the last row.
  csv.erase(csv.rfind('\n', csv.size() - 2) + 1);
  EXPECT_NE(CsvError(csv).find("81 state rows"), std::string::npos) << CsvError(csv);
  // Drop a column from row 3 (line 4).
  std::string bad = QTableToCsv(Sample(), ActionSet{});
  size_t line = 0;
  for (int k = 0; k < 3; ++k) line = bad.find('\n', line) + 1;
  bad.erase(bad.find(',', line), bad.find(',', bad.find(',', line) + 1) - bad.find(',', line));
  EXPECT_NE(CsvError(bad).find("q.csv:4: a state name and 9 values"), std::string::npos)
      << CsvError(bad);
}

TEST(QTable, CsvRejectsNonNumericAndMisorderedRows) {
  std::string csv = QTableToCsv(QTable{}, ActionSet{});
  const size_t at = csv.find(",0", csv.find('\n'));
  std::string nan_csv = csv;
  nan_csv.replace(at, 2, ",nan");
  EXPECT_NE(CsvError(nan_csv).find("q.csv:2: a finite number in column 2"), std::string::npos)
      << CsvError(nan_csv);
  std::string text_csv = csv;
  text_csv.replace(at, 2, ",abc");
  EXPECT_NE(CsvError(text_csv).find("found 'abc'"), std::string::npos);
  std::string swapped = csv;
  swapped.replace(swapped.find("Close/Close/Close/left_biased"), 29,
                  "Close/Close/Close/right_biased");
  EXPECT_NE(CsvError(swapped).find("expected"), std::string::npos);
}

TEST(QTable, CsvHeaderMustNameTheConfiguredActionsInOrder) {
  const std::string csv = QTableToCsv(Sample(), ActionSet{});
  const std::string header = csv.substr(0, csv.find('\n'));
  // Columns 2 and 3 swapped: the values would drive the wrong commands.
  auto cells = Split(header, ',');
  std::swap(cells[1], cells[2]);
  std::string swapped = "state";
  for (size_t k = 1; k < cells.size(); ++k) swapped += "," + cells[k];
  swapped += csv.substr(csv.find('\n'));
  EXPECT_NE(CsvError(swapped).find("q.csv:1: column 2 of the header: action 'v0.2_w-0.785'"),
            std::string::npos)
      << CsvError(swapped);
  // A table written for another action set is refused for the configured one, accepted for its own.
  ActionSet other;
  other.linear = {0.1, 0.5, 0.8};
  const std::string theirs = QTableToCsv(Sample(), other);
  EXPECT_THROW(ParseQTableCsv(theirs, "q.csv", ActionSet{}), InputError);
  EXPECT_EQ(ParseQTableCsv(theirs, "q.csv", other).values, Sample().values);
}

TEST(QTable, NpyErrorsSayWhatWasFoundAndFloat32Loads) {
  std::string npy = QTableToNpy(Sample());
  std::string shape = npy;
  shape.replace(shape.find("(81, 9)"), 7, "(80, 9)");
  try {
    ParseQTableNpy(shape, "q80.npy");
    FAIL() << "accepted an (80, 9) table";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("found (80,9)"), std::string::npos) << e.what();
  }
  // The same table as float32 loads (values converted to double).
  std::string f32 = npy.substr(0, npy.size() - 81 * 9 * 8);
  f32.replace(f32.find("'<f8'"), 5, "'<f4'");
  for (double v : Sample().values) {
    const auto f = static_cast<float>(v);
    f32.append(reinterpret_cast<const char*>(&f), sizeof f);
  }
  const QTable q = ParseQTableNpy(f32, "q32.npy");
  EXPECT_EQ(q.values[5], static_cast<double>(static_cast<float>(Sample().values[5])));
}

TEST(QTable, CsvWithAByteOrderMarkLoads) {
  const std::string csv = QTableToCsv(Sample(), ActionSet{});
  EXPECT_EQ(ParseQTableCsv("\xEF\xBB\xBF" + csv, "bom.csv", ActionSet{}).values, Sample().values);
}

TEST(QTable, NpyRejectsWrongShapeAndType) {
  std::string npy = QTableToNpy(Sample());
  std::string shape = npy;
  shape.replace(shape.find("(81, 9)"), 7, "(9, 81)");
  EXPECT_THROW(ParseQTableNpy(shape, "q.npy"), InputError);
  std::string type = npy;
  type.replace(type.find("<f8"), 3, "<f4");
  EXPECT_THROW(ParseQTableNpy(type, "q.npy"), InputError);
  EXPECT_THROW(ParseQTableNpy(npy.substr(0, npy.size() - 8), "q.npy"), InputError);
  EXPECT_THROW(ParseQTableNpy("hello", "q.npy"), InputError);
  // A key numpy does not write, in the header's padding (same length): numpy refuses the file.
  std::string extra = npy;
  const size_t pad = extra.find("}");
  extra.replace(pad, 9, "'x': 1, }");
  EXPECT_NE(testing::ErrorOf([&] {
              ParseQTableNpy(extra, "x.npy");
            }).find("x.npy: header fields descr, fortran_order and shape only, found 4"),
            std::string::npos);
}

TEST(QTable, LoadPicksTheFormatByExtension) {
  testing::TempDir dir;
  SaveQTable(Sample(), ActionSet{}, dir / "q.csv");
  SaveQTable(Sample(), ActionSet{}, dir / "q.npy");
  EXPECT_EQ(LoadQTable(dir / "q.csv", ActionSet{}).values, Sample().values);
  EXPECT_EQ(LoadQTable(dir / "q.npy", ActionSet{}).values, Sample().values);
  std::ofstream(dir / "q.txt") << "x";
  EXPECT_THROW(LoadQTable(dir / "q.txt", ActionSet{}), InputError);
  EXPECT_THROW(LoadQTable(dir / "missing.csv", ActionSet{}), InputError);
}

TEST(Io, AtomicWriteLeavesNoTemporaryFile) {
  testing::TempDir dir;
  WriteFileAtomic(dir / "a.txt", "hello");
  EXPECT_EQ(ReadFile(dir / "a.txt"), "hello");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic(dir / "no/such/dir/a.txt", "x"), OutputError);
}

// Under ulimit -f the error named "out/.staging-12/qtable.npy", a path nobody can look at.
TEST(Io, AnErrorInAStagingFolderNamesTheFileItStandsFor) {
  const OutputError staged("out/.staging-12/qtable.npy", "File too large");
  EXPECT_STREQ(ForFinalPath(staged, "out/.staging-12", "out").what(),
               "out/qtable.npy: cannot write (File too large)");
  const OutputError elsewhere("other/qtable.npy", "File too large");
  EXPECT_STREQ(ForFinalPath(elsewhere, "out/.staging-12", "out").what(), elsewhere.what());
  EXPECT_STREQ(ForFinalPath(staged, "out/.staging-1", "out").what(), staged.what());
}

TEST(Io, AFifoNobodyReadsIsRefusedAtOnceNotWaitedOn) {
  testing::TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "f.json").c_str(), 0644), 0);
  // Opening it to write would block until a reader came, for ever.
  try {
    WriteFileAtomic(dir / "f.json", "{}");
    FAIL() << "expected an OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("a pipe that nobody reads"), std::string::npos);
  }
}

TEST(Io, AFileIsReadToItsEndNotToTheSizeItReports) {
  // /proc files report 0 bytes; the reads, capped, decide (a file appended to while it is read
  // stops at the cap instead of being read for ever).
  EXPECT_NE(ReadFile("/proc/self/status").find("Name:"), std::string::npos);
}

// A text file beyond 4 MiB is refused before a parser sees it (yaml-cpp held about 60 bytes a
// byte: a 15 MB configuration took 970 MB), naming both sizes in bytes; binary files (map images)
// may be larger.
TEST(Io, ATextFileBeyondItsCapIsRefusedBeforeParsing) {
  testing::TempDir dir;
  const std::string path = dir / "big.yaml";
  std::ofstream(path, std::ios::binary) << std::string(kMaxTextFileBytes + 1, '#');
  try {
    ReadFile(path);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a file of at most 4 MiB (4194304 bytes), but it has "
                                         "4194305 bytes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadFile(path, kMaxBinaryFileBytes).size(), kMaxTextFileBytes + 1);
}

TEST(Io, PendingFilesAreWhatASignalHandlerRemoves) {
  testing::TempDir dir;
  std::ofstream(dir / "tmp") << "half";
  std::ofstream(dir / "done") << "whole";
  {
    const PendingFile pending(dir / "tmp");
    { const PendingFile finished(dir / "done"); }  // let go: no longer removed
    RemovePendingFiles();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "done"));
}

}  // namespace
}  // namespace wallfollow
