// Table-driven hardening checks (issue: "every accepted input ends, in bounded memory, with a
// right answer or one clear line"): run `lyapkit ARGS` with a wall-clock limit, measure the
// child's peak memory, and check the outcome of one case.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {

// Limits every hardening case must meet (the acceptance: 60 s and 1 GB).
constexpr int kCaseSeconds = 60;
constexpr long kCaseMaxRssKiB = 1024L * 1024L;

struct BoundedRun {
  RunResult run;
  double seconds = 0;
  long max_rss_kib = 0;  // peak resident memory of the process and its children
  bool timed_out = false;
};

// Runs `lyapkit ARGS` (shell text) under `timeout -s KILL`, measuring time and peak memory;
// with `address_space_kib` > 0 also under that address-space limit (`ulimit -v`), except in an
// AddressSanitizer build, whose shadow memory reserves terabytes of address space: there the
// peak memory measured is the bound to check.
inline BoundedRun run_lyapkit_bounded(const std::string& args, int seconds = kCaseSeconds,
                                      long address_space_kib = 0) {
  const TempDir dir;
  const std::string out = dir.file("stdout").string(), err = dir.file("stderr").string();
#if defined(__SANITIZE_ADDRESS__)
  address_space_kib = 0;
#endif
  const std::string limit =
      address_space_kib > 0 ? "ulimit -v " + std::to_string(address_space_kib) + " && " : "";
  const std::string command = limit + "exec timeout -s KILL " + std::to_string(seconds) +
                              " '" LYAPKIT_BIN "' " + args + " >'" + out + "' 2>'" + err +
                              "' </dev/null";
  BoundedRun b;
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int raw = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &raw, 0, &usage) != pid) {
    ADD_FAILURE() << "could not run: " << args;
    return b;
  }
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  b.max_rss_kib = usage.ru_maxrss;
  b.run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  b.timed_out = b.run.status == 137 || (WIFSIGNALED(raw) && WTERMSIG(raw) == SIGKILL);
  b.run.out = read_text(out);
  b.run.err = read_text(err);
  return b;
}

// One hardening case: ARGS either fails with one clear stderr line containing `message`
// (non-empty), or succeeds (message empty) with a JSON object on stdout when `--json` is given.
struct HardeningCase {
  std::string args;
  std::string message;  // substring of the one error line; "" = must succeed
  // For a successful --json case: checks that the answer is right (optional).
  std::function<void(const nlohmann::json&)> check = nullptr;
};

// Checks one case: within the limits; no abort, sanitizer report or internal error; and the
// expected outcome.
inline void check_hardening_case(const HardeningCase& c) {
  SCOPED_TRACE("lyapkit " + c.args);
  const BoundedRun b = run_lyapkit_bounded(c.args);
  ASSERT_FALSE(b.timed_out) << "did not end within " << kCaseSeconds << " s";
  EXPECT_LE(b.max_rss_kib, kCaseMaxRssKiB) << "peak memory " << b.max_rss_kib / 1024 << " MiB";
  EXPECT_EQ(b.run.err.find("internal error"), std::string::npos) << b.run.err;
  EXPECT_EQ(b.run.err.find("Sanitizer"), std::string::npos) << b.run.err;
  EXPECT_EQ(b.run.err.find("runtime error"), std::string::npos) << b.run.err;
  if (c.message.empty()) {
    EXPECT_EQ(b.run.status, 0) << b.run.err;
    if (c.args.find("--json") != std::string::npos) {
      nlohmann::json j;
      ASSERT_NO_THROW(j = nlohmann::json::parse(b.run.out)) << b.run.out;
      if (c.check) c.check(j);
    }
  } else {
    EXPECT_NE(b.run.status, 0) << b.run.out;
    EXPECT_EQ(b.run.out, "") << "nothing on stdout for an error";
    EXPECT_EQ(line_count(b.run.err), 1) << b.run.err;
    EXPECT_EQ(b.run.err.rfind("lyapkit: ", 0), 0u) << b.run.err;
    EXPECT_NE(b.run.err.find(c.message), std::string::npos)
        << "expected '" << c.message << "' in: " << b.run.err;
    EXPECT_LT(b.run.err.size(), 400u) << "one clear line, not a dump: " << b.run.err;
  }
}

}  // namespace lyapkit::test
