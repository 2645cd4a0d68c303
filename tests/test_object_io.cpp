#include "trigrasp/planner/object_io.hpp"

#include "trigrasp/planner/shapes.hpp"
#include "trigrasp/support/atomic_file.hpp"

#include "support/messages.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    (void)ParseObjectCsv(text, "obj.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* const kSquare = "x,y\n0,0\n1,0\n2,0\n2,1\n1,1\n0,1\n";

TEST(ObjectIo, ParsesPointsCommentsAndEstimatesNormals) {
  const Object o = ParseObjectCsv(std::string("# a square\n\n") + kSquare, "sq");
  ASSERT_EQ(o.size(), 6);
  EXPECT_TRUE(o.counter_clockwise);
  // Inward normal at the middle of the bottom edge points up.
  EXPECT_NEAR(o.theta[1], M_PI / 2, 1e-12);
  // The same square clockwise keeps its order and still gets inward normals.
  const Object cw = ParseObjectCsv("x,y\n0,1\n1,1\n2,1\n2,0\n1,0\n0,0\n", "cw");
  EXPECT_FALSE(cw.counter_clockwise);
  EXPECT_NEAR(cw.theta[1], -M_PI / 2, 1e-12);
}

TEST(ObjectIo, RoundTripsWithTheta) {
  const Object e = MakeEllipse(40, 1, 3);
  const Object back = ParseObjectCsv(FormatObjectCsv(e, "ellipse"), "e");
  ASSERT_EQ(back.size(), 40);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(back.points[static_cast<size_t>(i)], e.points[static_cast<size_t>(i)]);
    EXPECT_EQ(back.theta[static_cast<size_t>(i)], e.theta[static_cast<size_t>(i)]);
  }
}

TEST(ObjectIo, BadInputNamesTheProblem) {
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,0\n1,zz\n"), std::regex(R"(obj\.csv:3: cannot parse y value 'zz')")));
  EXPECT_TRUE(std::regex_search(ErrorOf("a,b\n0,0\n"), std::regex(R"(obj\.csv:1: expected a header)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,0,1\n"), std::regex(R"(obj\.csv:2: expected 2 fields)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,nan\n"), std::regex(R"(obj\.csv:2: y value 'nan' is not finite)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,inf\n"), std::regex(R"(not finite)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,0\n1,0\n1,1\n"), std::regex(R"(3 points, at least 6)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,0\n1,0\n1,0\n2,1\n1,1\n0,1\n"),
                                std::regex(R"(obj\.csv:4: point 3 repeats point 2)")));
  // A bow tie: edges 1-2 and 4-5 cross.
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y\n0,0\n1,1\n2,2\n2,0\n1,-1\n0,2\n"), std::regex(R"(crosses itself)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x,y,theta\n0,0,0\n1,0,1\n2,0,inf\n"), std::regex(R"(theta value 'inf')")));
  EXPECT_TRUE(std::regex_search(ErrorOf("# only a comment\n"), std::regex(R"(no header)")));
  EXPECT_TRUE(
      std::regex_search(ErrorOf("x,y\n1e999,0\n"), std::regex(R"(obj\.csv:2: x value '1e999' is out of range)")));
  EXPECT_TRUE(std::regex_search(ErrorOf("x, y\n0,0,\n"), std::regex(R"(obj\.csv:2: expected 2 fields, found 3)")));
  EXPECT_TRUE(
      std::regex_search(ErrorOf("x,y\n0,0\n1,0\n2,0\n3,0\n4,0\n5,0\n"), std::regex(R"(crosses itself|no area)")));
}

TEST(ObjectIo, DirectoryIsNamed) {
  try {
    (void)ReadObjectCsv(std::filesystem::temp_directory_path().string());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(R"(is a directory)")));
  }
}

TEST(ObjectIo, MissingFileIsNamed) {
  try {
    (void)ReadObjectCsv("/nonexistent/trigrasp/obj.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(R"(/nonexistent/trigrasp/obj\.csv: cannot open)")));
  }
}

TEST(AtomicFile, WritesWholeFilesAndLeavesNoTemporaries) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "trigrasp_atomic_test";
  fs::remove_all(dir);
  const std::string path = (dir / "sub" / "out.txt").string();
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  std::ifstream in(path);
  std::string got;
  std::getline(in, got);
  EXPECT_EQ(got, "second");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "sub")) ++files;
  EXPECT_EQ(files, 1);
  EXPECT_THROW(WriteFileAtomic("/proc/trigrasp/cannot", "x"), IoError);
  fs::remove_all(dir);
}

// All or nothing: when one file of a set cannot be written, none of the set
// replaces what was there, no temporary is left, and the error is an
// IoError naming the path and the OS's reason.
TEST(AtomicFile, ASetIsWrittenWholeOrNotAtAll) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "trigrasp_atomic_set_test";
  fs::remove_all(dir);
  const std::string a = (dir / "a.txt").string(), b = (dir / "b.txt").string(), file = (dir / "file").string();
  WriteFilesAtomic({{a, "old a"}, {b, "old b"}, {file, "x"}});
  try {
    WriteFilesAtomic({{a, "new a"}, {b, "new b"}, {file + "/c.txt", "c"}});
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), file + ": cannot create the folder: Not a directory");
  }
  EXPECT_EQ(ReadFileText(a), "old a");
  EXPECT_EQ(ReadFileText(b), "old b");
  int files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 3);  // no temporary
  WriteFilesAtomic({{a, "new a"}, {b, "new b"}});
  EXPECT_EQ(ReadFileText(a), "new a");
  EXPECT_EQ(ReadFileText(b), "new b");
  // The temporaries' names, and the orphans a killed writer leaves.
  EXPECT_EQ(TempFilePath(a), a + ".tmp." + std::to_string(::getpid()));
  EXPECT_TRUE(IsTempFileName("cell.csv.tmp.123"));
  EXPECT_FALSE(IsTempFileName("cell.csv.tmp."));
  EXPECT_FALSE(IsTempFileName("cell.tmp.csv"));
  EXPECT_FALSE(IsTempFileName(".tmp.12"));
  WriteFileAtomic((dir / "sub" / "x.svg.tmp.99").string(), "half");
  WriteFileAtomic((dir / "y.csv.tmp.1").string(), "half");
  EXPECT_EQ(RemoveOrphanTempFiles(dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / "sub" / "x.svg.tmp.99"));
  EXPECT_TRUE(fs::exists(a));
  EXPECT_EQ(RemoveOrphanTempFiles((dir / "none").string()), 0);
  fs::remove_all(dir);
}

TEST(AtomicFile, FolderListingsAreSortedAndSayWhatIsMissing) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "trigrasp_listing_test";
  fs::remove_all(dir);
  WriteFileAtomic((dir / "b.csv").string(), kSquare);
  WriteFileAtomic((dir / "a.csv").string(), kSquare);
  WriteFileAtomic((dir / "c.txt").string(), "x");
  fs::create_directories(dir / "folder.csv");
  const std::string a = (dir / "a.csv").string(), b = (dir / "b.csv").string();
  // Every entry so named, a folder too (its reader refuses it); none for a missing folder.
  EXPECT_EQ(EntriesWithExtension(dir.string(), ".csv"),
            (std::vector<std::string>{a, b, (dir / "folder.csv").string()}));
  EXPECT_TRUE(EntriesWithExtension((dir / "none").string(), ".csv").empty());
  // Regular files only, and a missing folder or no file is an error.
  EXPECT_EQ(FilesWithExtension(dir.string(), ".csv"), (std::vector<std::string>{a, b}));
  const auto message = [](const std::string& d, const std::string& ext) {
    return testing::ThrownMessage([&] { (void)FilesWithExtension(d, ext); });
  };
  EXPECT_EQ(message((dir / "none").string(), ".csv"), (dir / "none").string() + ": not a directory");
  EXPECT_EQ(message(dir.string(), ".png"), dir.string() + ": no .png files");
  // The object of a listed file is named after it.
  EXPECT_EQ(ReadNamedObjectCsv(b).name, "b");
  EXPECT_EQ(ReadNamedObjectCsv(b).size(), 6);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace trigrasp
