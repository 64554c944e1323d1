// A model file (SPEC §8) with a [jump] for the eCCT tests: smib (models/smib.toml) whose clearing
// kicks the speed by W rad/s. The inception jump is none (the pre-fault and fault stages both
// have on = 0), the clearing jump adds W (on = 1 after it), so the post-clearing state starts
// W rad/s away from the SEP and, for a large W, lands where V dips below c far from the region.
#pragma once

namespace lyapkit::test {

inline constexpr const char* kKickModel = R"toml(
name = "kick"
description = "smib whose clearing kicks the speed by W"
states = ["delta", "omega"]
units = ["rad", "rad/s"]
periodic = { delta = 6.283185307179586 }
[parameters]
Pm = 0.9
Pmax = 2.0
D = 0.15
M = 0.1
W = 5.0
on = 0.0
[dynamics]
delta = "omega"
omega = "(Pm - Pmax*sin(delta) - D*omega)/M"
[equilibrium]
delta = 0.5
omega = 0.0
[fault]
Pmax = 0.4
[post_fault]
on = 1.0
[jump]
omega = "omega + new_W*(new_on - old_on)"
)toml";

}  // namespace lyapkit::test
