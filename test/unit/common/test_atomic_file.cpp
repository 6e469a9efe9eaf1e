// writeFileAtomically: the whole file or nothing, and errors that name the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "agri_fly/common/atomic_file.h"

namespace agri_fly {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("agri_fly_test_atomic_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Returns what() of the runtime_error f throws, or "" if it throws none.
template <typename F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, WritesTheBytesAndReplacesAnOldFile) {
  const fs::path dir = freshDir("write");
  const std::string path = (dir / "report.json").string();
  std::string bytes("binary\0zero\n", 12);
  writeFileAtomically(path, bytes);
  EXPECT_EQ(readAll(path), bytes);
  writeFileAtomically(path, "short");  // a shorter file replaces, not overwrites, the old one
  EXPECT_EQ(readAll(path), "short");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, CreatesMissingParentFolders) {
  const fs::path dir = freshDir("parents");
  const std::string path = (dir / "a" / "b" / "file.txt").string();
  writeFileAtomically(path, "x");
  EXPECT_EQ(readAll(path), "x");
  fs::remove_all(dir);
}

TEST(AtomicFile, FailedRenameLeavesTheTargetAndNoTemporaryFile) {
  // A directory in the target's place: the temporary file is written, the rename fails.
  const fs::path dir = freshDir("rename");
  const fs::path target = dir / "occupied";
  fs::create_directories(target / "inside");
  const std::string message = errorOf([&] { writeFileAtomically(target.string(), "new"); });
  EXPECT_EQ(message.rfind(target.string() + ": ", 0), 0u) << message;
  EXPECT_FALSE(fs::exists(target.string() + ".tmp"));
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableFolderIsAnErrorNamingThePath) {
  // A regular file where a parent folder should be: nothing can be created below it.
  const fs::path dir = freshDir("parent_is_file");
  writeFileAtomically((dir / "plain").string(), "x");
  const std::string path = (dir / "plain" / "file.json").string();
  const std::string message = errorOf([&] { writeFileAtomically(path, "{}"); });
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
  EXPECT_EQ(readAll(dir / "plain"), "x");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace agri_fly
