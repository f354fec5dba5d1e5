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
