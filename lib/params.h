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

  // Sets one parameter from text. Throws Error naming the key for an unknown key or a
  // value that is not a finite number.
  void set(const std::string& key, const std::string& value);
  // Parses "KEY=VALUE" as given to --set.
  void apply_override(const std::string& assignment);
  // Reads KEY = number pairs from a TOML file (top-level table). Throws Error for a missing
  // file, a syntax error, an unknown key or a non-numeric value, naming file and key.
  void load_toml(const std::string& path);
  // Throws Error naming the parameter if the values cannot describe a physical system
  // (negative resistance or gain, zero impedance, non-positive voltage or current...).
  void validate() const;
};

struct ParamInfo {
  const char* key;
  double Params::*member;
  const char* unit;
  const char* meaning;
};

// Every key accepted by --set and --config, in SPEC §7 order.
const std::vector<ParamInfo>& param_table();

}  // namespace lyapkit
