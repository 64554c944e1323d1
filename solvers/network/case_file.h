// A power-flow case as MATPOWER stores it (case format version 2: mpc.baseMVA, mpc.bus,
// mpc.gen, mpc.branch), the exchange format of most open power-system tools. Only the columns
// a load flow needs are kept; other mpc.* fields (gencost, bus_name, ...) are ignored.
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

enum class BusType { kPQ = 1, kPV = 2, kSlack = 3 };

struct CaseBus {
  int id = 0;
  BusType type = BusType::kPQ;
  double pd = 0, qd = 0;  // load, MW and Mvar
  double gs = 0, bs = 0;  // shunt, MW and Mvar consumed at 1 p.u. voltage
  double vm = 1, va = 0;  // voltage magnitude p.u., angle degrees (the load flow's start)
  double base_kv = 0;     // base voltage, kV (0 if the file leaves it unset)
};

struct CaseGen {
  int bus = 0;
  double pg = 0, qg = 0;  // MW, Mvar
  double vg = 1;          // voltage set point, p.u.
};

// A line or transformer (MATPOWER's π model with an off-nominal tap at the from end).
struct CaseBranch {
  int from = 0, to = 0;
  double r = 0, x = 0, b = 0;  // p.u. on baseMVA; b is the total line charging
  double ratio = 0;            // tap ratio; 0 means 1 (a line)
  double shift_deg = 0;        // phase shift, degrees
};

struct PowerCase {
  std::string source;  // the file it was read from (in error messages)
  double base_mva = 100;
  std::vector<CaseBus> buses;  // in-service elements only (status 1)
  std::vector<CaseGen> gens;
  std::vector<CaseBranch> branches;

  // Index of bus `id` in `buses`, or −1.
  int bus_index(int id) const;
  // Index of the in-service generator at bus `id`, or −1.
  int gen_index(int id) const;
};

// Parses MATPOWER case text. `source` names it in errors. Throws Error
// ("network: FILE line N: mpc.bus row R column C (vm): ...") for a missing field, a short
// row, a value that is not a finite number, an unknown bus type, a reference to a missing
// bus, no or several slack buses, or a branch with zero impedance.
PowerCase parse_matpower_case(const std::string& text, const std::string& source);
// Reads and parses a case file; throws Error naming the file if it cannot be read.
PowerCase read_matpower_case(const std::string& path);

}  // namespace lyapkit
