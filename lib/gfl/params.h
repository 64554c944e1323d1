// System parameters of the single-machine GFL model (SPEC §1), per unit unless the key says
// otherwise, with the paper's Table VI as defaults.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

struct Params {
  double Rc = 0.0, Xc = 0.36;    // converter-side impedance Z_c, p.u.
  double Rg = 0.0, Xg = 0.12;    // grid impedance Z_g, p.u.
  double Rl = 0.5, Xl = 5.0;     // load impedance Z_l, p.u.
  double Ug = 1.1;               // grid voltage, p.u.
  double Ki = 100.0, Kp = 10.0;  // PLL PI gains
  double Ic = 1.0;               // converter current amplitude, p.u.
  double phi_I = 0.0;            // current angle to the PLL d-axis, rad
  double Rf_ohm = 1.0;           // fault resistance, ohm (R_f / 529 in p.u.)

  // Sets one parameter from text (lib/number_text.h grammar). Throws Error naming the key
  // for an unknown key or a text that is not a decimal number.
  void set(const std::string& key, const std::string& value);
  // Parses "KEY=VALUE" as given to --set.
  void apply_override(const std::string& assignment);
  // Reads KEY = number pairs from a TOML file (top-level table). Throws Error for an empty
  // name, a missing file, a syntax error, an unknown key or a value that is not a decimal
  // number (strings, booleans, hex/octal/binary integers, inf, nan), naming file and key.
  void load_toml(const std::string& path);
  // Throws Error naming the parameter, its range and unit if a value lies outside its
  // plausible range (param_table()) or the impedances cannot describe a network (Z_g = 0,
  // Z_l = 0).
  void validate(const char* where) const;
};

// One parameter and its plausible range [min, max]: physically meaningful values for a
// converter on a grid, wide enough for any study, narrow enough that every command ends in
// bounded time (a PLL gain of 1e308 makes the dynamics infinitely stiff).
struct ParamInfo {
  const char* key;
  double Params::*member;
  const char* unit;
  const char* meaning;
  double min, max;
};

// Every key accepted by --set and --config, in SPEC §7 order.
const std::vector<ParamInfo>& param_table();
// The entry of `key`; throws Error("WHERE: unknown parameter ...") listing the known keys.
const ParamInfo& param_info(const std::string& key, const std::string& where);
// Throws Error("WHERE: KEY must be in [MIN, MAX] UNIT (MEANING), got VALUE") when `value`
// lies outside the parameter's range.
void check_param_range(const ParamInfo& info, double value, const std::string& where);

}  // namespace lyapkit
