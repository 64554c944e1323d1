// A model file (SPEC §8, TOML) as data: its sections and entries with their source lines,
// before any expression is parsed (symbolic/model/model_file.h turns it into Systems). Messages
// name the file, the line and the key: "models/smib.toml:12: dynamics.omega: ...".
#pragma once

#include <string>
#include <vector>

namespace lyapkit {

struct ModelSpec {
  // KEY = number or KEY = "expression", at `line`.
  struct Entry {
    std::string key;
    int line = 0;
    double number = 0.0;  // number sections
    std::string text;     // expression sections
  };
  // A table, entries in file order.
  struct Section {
    bool present = false;
    int line = 0;  // the [header] line (0 when absent)
    std::vector<Entry> entries;
  };

  std::string source;  // file path (or a label for text), for messages
  std::string name, description;
  std::vector<std::string> states, units;
  int states_line = 0;
  Section periodic, parameters, derived, dynamics, equilibrium, fault, post_fault, jump;

  // Throws Error "SOURCE:LINE: KEY: message".
  [[noreturn]] void fail(int line, const std::string& key, const std::string& message) const;
};

// A model file is read whole; a longer one is refused before its text is read (the shipped
// models are under 3 KiB; a bigger file is not a hand-written model).
inline constexpr long kMaxModelFileBytes = 1L << 20;

// A number a model may hold: finite, and 0 or normal (|x| >= 2.2250738585072014e-308). GiNaC's
// numbers (CLN double-floats) have no subnormals: one stops CLN with "floating point underflow".
bool is_model_number(double x);
inline constexpr const char* kModelNumberRule =
    "a finite number, 0 or of magnitude >= 2.2250738585072014e-308 (a normal double)";

// `text` for a one-line error message: control characters as \xNN, at most `max_chars`
// characters (then "...").
std::string message_text(const std::string& text, size_t max_chars = 60);

// Reads a model file. Throws Error naming file, line and key for a missing or unreadable file,
// one larger than kMaxModelFileBytes, a TOML syntax error, an unknown top-level key, or a value
// of the wrong type (numbers in periodic, parameters, equilibrium, fault, post_fault, each
// is_model_number; strings in derived, dynamics, jump; states and units arrays of strings;
// name, description and units without control characters).
ModelSpec read_model_spec(const std::string& path);
// The same from text; `source` names it in messages.
ModelSpec parse_model_spec(const std::string& text, const std::string& source);

}  // namespace lyapkit
