// Helpers shared by the command-line tests (tests/apps/cli_*_test.cpp): run the lyapkit program
// (LYAPKIT_BIN, set by tests/CMakeLists.txt) or any shell command as a separate process, with
// stdout and stderr captured separately, and temp directories that clean up after themselves.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>

#ifndef LYAPKIT_BIN
#error "LYAPKIT_BIN (the path of the lyapkit program) must be defined; see tests/CMakeLists.txt"
#endif

namespace lyapkit::test {

// What one run of a process produced.
struct RunResult {
  int status = -1;  // exit code; -1 when the process did not exit normally
  std::string out, err;
};

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// The number of newlines in `text`; a one-line message has exactly one.
inline int line_count(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// A fresh directory under the system temp dir, removed with everything in it at scope exit.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("lyapkit_cli_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// Runs COMMAND (shell text) with stdin from /dev/null, capturing stdout and stderr separately
// in temp files.
inline RunResult run_shell(const std::string& command) {
  const TempDir dir;
  const std::filesystem::path out = dir.file("stdout"), err = dir.file("stderr");
  const int raw = std::system(
      (command + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null").c_str());
  RunResult r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

// Runs `lyapkit ARGS` through the shell (ARGS is shell text).
inline RunResult run_lyapkit(const std::string& args) {
  return run_shell("'" LYAPKIT_BIN "' " + args);
}

// Runs ARGS, expects success, nothing on stderr and one JSON object on stdout; returns it.
// json::parse rejects anything but whitespace after the object, so this also checks that
// stdout holds nothing but the JSON.
inline nlohmann::json run_json(const std::string& args) {
  const RunResult r = run_lyapkit(args);
  EXPECT_EQ(r.status, 0) << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err, "") << args;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(r.out);
  } catch (const nlohmann::json::parse_error& e) {
    ADD_FAILURE() << args << ": stdout is not one JSON value: " << e.what() << "\n" << r.out;
  }
  EXPECT_TRUE(j.is_object()) << args;
  return j;
}

}  // namespace lyapkit::test
