// A model file (SPEC §8, TOML) as data: its sections and entries with their source lines,
// before any expression is parsed (symbolic/model_file.h turns it into Systems). Messages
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

// Reads a model file. Throws Error naming file, line and key for a missing or unreadable file,
// a TOML syntax error, an unknown top-level key, or a value of the wrong type (numbers in
// periodic, parameters, equilibrium, fault, post_fault; strings in derived, dynamics, jump;
// states and units arrays of strings; non-finite numbers).
ModelSpec read_model_spec(const std::string& path);
// The same from text; `source` names it in messages.
ModelSpec parse_model_spec(const std::string& text, const std::string& source);

}  // namespace lyapkit
