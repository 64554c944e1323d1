// The outcome of a critical-level search (SPEC §4, Zubov "Critical level") in any dimension.
#pragma once

namespace lyapkit {

enum class CriticalLevelStatus {
  kOk,               // c found and the sublevel set passed the check
  kUnverified,       // c found but the check failed (see message)
  kNoCriticalPoint,  // V̇ < 0 on every ray up to the search radius: no finite level found
};
const char* critical_level_status_name(CriticalLevelStatus status);

}  // namespace lyapkit
