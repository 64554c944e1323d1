// Shared by the codegen command's tests (tests/apps/cli_codegen*_test.cpp): one run of
// `lyapkit codegen ARGS --out DIR/FILE`.
#pragma once

#include <string>

#include "tests/apps/cli_runner.h"

namespace lyapkit::test {

// The paper's V (SPEC §7 acceptance): Zubov M = 16, phi = (1, 0, 0.05).
inline const std::string kZubov16 = "--method zubov --degree 16 --phi 1,0,0.05";

struct CodegenRun {
  std::string header;  // DIR/FILE, the path given to --out
  RunResult run;
};

inline CodegenRun run_codegen(const TempDir& dir, const std::string& file,
                              const std::string& args) {
  const std::string header = dir.file(file).string();
  return {header, run_lyapkit("codegen " + args + " --out '" + header + "'")};
}

}  // namespace lyapkit::test
