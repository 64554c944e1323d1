// lib/atomic_file.h: a file is replaced whole or not at all; failures throw naming the input.
#include "lib/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/expect_error.h"

namespace lyapkit {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder, removed at scope exit.
struct Folder {
  fs::path path = fs::temp_directory_path() / ("lyapkit_atomic_" + std::to_string(::getpid()) +
                                               "_" + std::to_string(counter++));
  Folder() { fs::create_directories(path); }
  ~Folder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  static inline int counter = 0;
};

// Only `name` is left in the folder: no temporary file survives.
void expect_only(const Folder& folder, const std::string& name) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder.path)) {
    ++files;
    EXPECT_EQ(entry.path().filename(), name);
  }
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, WritesANewFileAndReplacesAnOldOne) {
  const Folder folder;
  const fs::path file = folder.path / "out.csv";
  write_file_atomically(file.string(), "first\n", "--csv");
  EXPECT_EQ(read(file), "first\n");
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
  fs::permissions(file, fs::perms::owner_read | fs::perms::owner_write);
  write_file_atomically(file.string(), "second, longer\n", "--csv");
  EXPECT_EQ(read(file), "second, longer\n");
  // The replaced file's mode is kept.
  EXPECT_EQ(fs::status(file).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  expect_only(folder, "out.csv");
}

TEST(AtomicFile, RefusesFoldersAndEmptyNames) {
  const Folder folder;
  expect_error([&] { write_file_atomically(folder.path.string(), "x", "--out"); },
               "--out: " + folder.path.string() + " is a folder");
  expect_error([] { write_file_atomically("", "x", "--out"); }, "--out: the file name is empty");
}

TEST(AtomicFile, AMissingFolderThrowsNamingThePath) {
  const Folder folder;
  const std::string path = (folder.path / "missing" / "x.h").string();
  expect_error([&] { write_file_atomically(path, "x", "--out"); },
               "--out: cannot write " + path + ": No such file or directory");
  EXPECT_FALSE(fs::exists(path));
}

// Holds the file-size limit of this process at `bytes` (writes beyond it fail with EFBIG,
// for root too: a full disk in miniature) and restores it at scope exit.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_signal_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = saved_;
    small.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &small);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_signal_);
  }

 private:
  rlimit saved_{};
  void (*previous_signal_)(int) = nullptr;
};

TEST(AtomicFile, AFailedWriteKeepsTheOldContentAndLeavesNoTemporaryFile) {
  const Folder folder;
  const fs::path file = folder.path / "header.h";
  write_file_atomically(file.string(), "old header\n", "--out");
  const std::string big(64 * 1024, 'x');
  {
    const FileSizeLimit limit(4096);
    expect_error([&] { write_file_atomically(file.string(), big, "--out"); },
                 "--out: cannot write " + file.string() + ": File too large");
  }
  EXPECT_EQ(read(file), "old header\n");
  expect_only(folder, "header.h");
}

TEST(AtomicFile, ANonRegularTargetIsWrittenDirectlyAndAFullDeviceThrows) {
  write_file_atomically("/dev/null", "anything\n", "--trace");
  expect_error([] { write_file_atomically("/dev/full", "data\n", "--trace"); },
               "--trace: cannot write /dev/full: No space left on device");
}

}  // namespace
}  // namespace lyapkit
