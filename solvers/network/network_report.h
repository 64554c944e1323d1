// What `lyapkit network` reports (SPEC §6): the study's load flow and operating point, the
// run's options and its outcome, as one JSON object (to_json, the keys of `network --json`)
// or as text (report).
#pragma once

#include <string>

#include "solvers/network/multi_machine.h"
#include "solvers/network/study.h"

namespace lyapkit {

// One multi-machine run on a case, with the files its command wrote.
struct NetworkRun {
  std::string case_path;
  NetworkStudy study;
  MultiMachineOptions sim;
  MultiMachineResult result;
  std::string trace_csv, svg;  // paths of the trace and figure written; empty when none
  double seconds = 0;
};

// Throws Error naming a field whose number is not finite.
std::string to_json(const NetworkRun& run);
std::string report(const NetworkRun& run);

}  // namespace lyapkit
