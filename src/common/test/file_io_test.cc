#include "pourplan/common/file_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "pourplan/common/error.h"

namespace pourplan {
namespace {
namespace fs = std::filesystem;

TEST(FileIoTest, AtomicWriteReplacesWholeFileAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "pourplan_file_io_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path file = dir / "out.txt";
  WriteFileAtomically(file, "first");
  WriteFileAtomically(file, "second");
  EXPECT_EQ(ReadFile(file), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
  fs::remove_all(dir);
}

// A rename over a symbolic link or a device replaces it with a regular file (as root, over
// /dev/null): only regular files and new paths are written, and the checks say what is there.
TEST(FileIoTest, OnlyRegularFilesAreWrittenAndOutputsAreCheckedFirst) {
  const fs::path dir = fs::temp_directory_path() / "pourplan_file_io_special_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  WriteFileAtomically(dir / "target.txt", "kept");
  fs::create_symlink(dir / "target.txt", dir / "link.txt");
  auto message = [](const auto& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string link = (dir / "link.txt").string();
  EXPECT_EQ(message([&] { WriteFileAtomically(dir / "link.txt", "x"); }),
            link + ": cannot write: expected a regular file or a new path, found a symbolic link");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(ReadFile(dir / "target.txt"), "kept");
  EXPECT_EQ(message([&] { CheckOutputFile(dir / "link.txt", "-o"); }),
            "-o " + link + ": expected a regular file or a new path, found a symbolic link");
  EXPECT_EQ(message([&] { CheckOutputFile("/dev/null", "-o"); }),
            "-o /dev/null: expected a regular file or a new path, found a device");
  EXPECT_EQ(message([&] { CheckOutputFile(dir / "sub", ""); }),
            (dir / "sub").string() + ": expected a regular file or a new path, found a folder");
  EXPECT_EQ(message([&] { CheckOutputFile(dir / "none" / "x.json", "-o"); }),
            "-o " + (dir / "none" / "x.json").string() +
                ": expected a path in an existing folder, found no folder '" + (dir / "none").string() + "'");
  EXPECT_EQ(message([&] { CheckOutputDirectory(dir / "target.txt", "--plot"); }),
            "--plot " + (dir / "target.txt").string() + ": expected a folder or a new path, found a file");
  EXPECT_EQ(
      message([&] {
        CheckOutputDirectory(dir, "--out", {"ok.svg", "link.txt"});
      }),
      "--out " + dir.string() + ": link.txt: expected a regular file or a new path, found a symbolic link");
  // New paths and regular files pass.
  EXPECT_EQ(message([&] { CheckOutputFile(dir / "target.txt", "-o"); }), "accepted");
  EXPECT_EQ(message([&] { CheckOutputFile(dir / "new.json", "-o"); }), "accepted");
  EXPECT_EQ(message([&] { CheckOutputDirectory(dir / "new", "--out", {"a.svg"}); }), "accepted");
  fs::remove_all(dir);
}

TEST(FileIoTest, ClearErrors) {
  try {
    WriteFileAtomically("/nonexistent-dir-xyz/out.txt", "x");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent-dir-xyz/out.txt: cannot write: folder '/nonexistent-dir-xyz' does not exist");
  }
  try {
    (void)ReadFile("/nonexistent-file-xyz.yaml");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent-file-xyz.yaml: file not found");
  }
}

}  // namespace
}  // namespace pourplan
