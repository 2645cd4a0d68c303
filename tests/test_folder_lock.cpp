// folder_lock.hpp: one process per output folder. A second holder is
// refused naming the first's pid, a dead holder's lock is taken over with a
// warning naming it, and the lock file goes with its holder.
#include "trigrasp/support/folder_lock.hpp"

#include "trigrasp/support/atomic_file.hpp"

#include "support/messages.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

namespace trigrasp {
namespace {

namespace fs = std::filesystem;

TEST(FolderLock, OneHolderAtATimeAndADeadOnesLockIsTakenOver) {
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_lock_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path file = dir / FolderLock::FileName();
  std::vector<std::string> warnings;
  const auto warn = [&warnings](const std::string& line) { warnings.push_back(line); };
  {
    const FolderLock lock((dir / "").string(), warn);  // creates the folder
    EXPECT_EQ(ReadFileText(file.string()), std::to_string(::getpid()) + "\n");
    // A second holder (another open file, as another process has) is refused.
    const std::string m = testing::ThrownMessage([&] { const FolderLock again(dir.string(), warn); });
    EXPECT_EQ(m, dir.string() + " is in use by process " + std::to_string(::getpid()) + " (lock " + file.string() +
                     "); wait for it to end or write elsewhere");
  }
  EXPECT_FALSE(fs::exists(file));  // released with its holder
  EXPECT_TRUE(warnings.empty());
  // A holder killed before it released: its pid stays in the file, its flock does not.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  WriteFileAtomic(file.string(), std::to_string(child) + "\n");
  {
    const FolderLock lock(dir.string(), warn);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "trigrasp: warning: took over the lock " + file.string() + " of process " +
                               std::to_string(child) + ", which ended without releasing it (killed)");
    EXPECT_EQ(ReadFileText(file.string()), std::to_string(::getpid()) + "\n");
  }
  EXPECT_FALSE(fs::exists(file));
  fs::remove_all(dir);
}

TEST(FolderLock, AFolderThatCannotBeCreatedIsAnIoError) {
  // The parent is a file: the OS's reason is named.
  const fs::path dir = fs::temp_directory_path() / ("trigrasp_lock_file_" + std::to_string(::getpid()));
  WriteFileAtomic(dir.string(), "a file");
  try {
    const FolderLock lock((dir / "sub").string());
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "sub").string() + ": cannot create the folder: Not a directory");
  }
  fs::remove(dir);
}

}  // namespace
}  // namespace trigrasp
