#include "symbolic/model/model_file.h"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "lib/error.h"
#include "lib/number_text.h"
#include "lib/poly/multi_index.h"
#include "symbolic/message_internal.h"
#include "symbolic/model/expression_system_internal.h"
#include "symbolic/model/expression_tape_internal.h"
#include "symbolic/model/expression_text_internal.h"
#include "symbolic/model/real_constant_internal.h"

namespace lyapkit {
namespace {

using internal::first_line;

// Parameter values of one stage by name, with the derived values appended in file order.
using Values = std::vector<NamedValue>;

class Builder {
 public:
  Builder(const ModelSpec& spec, const std::vector<std::string>& overrides) : spec_(spec) {
    declare_names();
    base_ = parameter_values(overrides);
    for (const auto& d : spec_.derived.entries)
      derived_.push_back(parse(d.text, "derived." + d.key, d.line, derived_scope(d.key)));
    parse_dynamics();
    for (const auto& j : spec_.jump.entries) {
      const int i = state_index(j.key, j.line, "jump." + j.key);
      jump_[i] = parse(j.text, "jump." + j.key, j.line, jump_scope_);
    }
  }

  std::shared_ptr<const ExpressionSystem> stage(const ModelSpec::Section& overrides,
                                                const char* label) const {
    Values params = base_;
    for (const auto& e : overrides.entries) set_parameter(params, e.key, e.number, e.line, label);
    const Values derived = derived_values(params, label);
    const GiNaC::lst values = substitution(params, derived, "");
    std::vector<GiNaC::ex> f;
    for (size_t i = 0; i < states_.size(); ++i) {
      const int line = dynamics_line_[i];
      const std::string key = "dynamics." + spec_.states[i];
      f.push_back(substitute(dynamics_[i], values, line, key, label));
      // The equation and its row of the Jacobian, so that an error names this line.
      try {
        std::vector<GiNaC::ex> row = {f.back()};
        for (const auto& x : states_) row.push_back(f.back().diff(x));
        compile_tape(row, states_, "x");
      } catch (const Error& e) {
        spec_.fail(line, key, strip(e.what()));
      } catch (const std::exception& e) {
        spec_.fail(line, key,
                   fmt::format("cannot evaluate in the {} stage: {}", label, first_line(e.what())));
      }
    }
    return make_expression_system(fmt::format("{} ({})", model_name(), label), state_info(), params,
                                  derived, states_, f, model_name());
  }

  // x⁺ of the switch from `from` to `to`: [jump] with old_X, new_X the two stages' values.
  ExpressionTape jump_tape(const System& from, const System& to) const {
    GiNaC::lst values;
    for (const auto& [prefix, system] : {std::pair{"old_", &from}, std::pair{"new_", &to}}) {
      const GiNaC::lst part = substitution(system->parameters(), system->derived(), prefix);
      for (const auto& rel : part) values.append(rel);
    }
    std::vector<GiNaC::ex> out;
    for (size_t i = 0; i < states_.size(); ++i)
      out.push_back(jump_.count(i) ? substitute(jump_.at(i), values, spec_.jump.line,
                                                "jump." + spec_.states[i], "switching")
                                   : GiNaC::ex(states_[i]));
    try {
      return compile_tape(out, states_, "jump");
    } catch (const Error& e) {
      spec_.fail(spec_.jump.line, "jump", strip(e.what()));
    } catch (const std::exception& e) {
      spec_.fail(spec_.jump.line, "jump", first_line(e.what()));
    }
  }

  Eigen::VectorXd guess() const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(states_.size());
    for (const auto& e : spec_.equilibrium.entries)
      x[state_index(e.key, e.line, "equilibrium." + e.key)] = e.number;
    return x;
  }

  std::string model_name() const {
    return spec_.name.empty() ? std::filesystem::path(spec_.source).stem().string() : spec_.name;
  }

 private:
  // "x: message" → "message" (the key is already in the location).
  static std::string strip(const char* what) {
    const std::string text(what);
    const auto colon = text.find(": ");
    return colon == std::string::npos ? text : text.substr(colon + 2);
  }

  // A name of GiNaC's parser: a letter, then letters, digits and _ (by a loop: std::regex
  // recurses once per character and overflowed the stack on a key of 100 000 characters).
  static bool is_name(const std::string& name) {
    const auto is = [](char c, bool first) {
      const auto u = static_cast<unsigned char>(c);
      return u < 0x80 && (std::isalpha(u) || (!first && (std::isdigit(u) || c == '_')));
    };
    if (name.empty() || !is(name[0], true)) return false;
    return std::all_of(name.begin() + 1, name.end(), [&](char c) { return is(c, false); });
  }

  void declare(const std::string& name, int line, const std::string& key) {
    static const std::set<std::string> kReserved = {"Pi", "Euler", "Catalan", "I", "t"};
    if (!is_name(name))
      spec_.fail(line, key,
                 fmt::format("'{}' is not a name (a letter, then letters, digits, _)",
                             message_text(name)));
    if (name.size() > static_cast<size_t>(kMaxNameChars))
      spec_.fail(line, key,
                 fmt::format("'{}' has {} characters; a name has at most {}", message_text(name),
                             name.size(), kMaxNameChars));
    if (kReserved.count(name) || name.rfind("old_", 0) == 0 || name.rfind("new_", 0) == 0)
      spec_.fail(line, key, fmt::format("'{}' is reserved", name));
    if (!names_.insert(name).second)
      spec_.fail(line, key,
                 fmt::format("'{}' is used twice (states, parameters and derived "
                             "values share one namespace)",
                             name));
  }

  void declare_names() {
    if (spec_.states.size() > static_cast<size_t>(kMaxStates))
      spec_.fail(spec_.states_line, "states",
                 fmt::format("{} states; a model has at most {} (the n-state polynomials of "
                             "zubov, atrm and codegen; every command keeps the same bound)",
                             spec_.states.size(), kMaxStates));
    for (const auto& s : spec_.states) {
      declare(s, spec_.states_line, "states");
      states_.emplace_back(s);
      scope_[s] = states_.back();
    }
    if (!spec_.units.empty() && spec_.units.size() != spec_.states.size())
      spec_.fail(spec_.states_line, "units",
                 fmt::format("{} units for {} states", spec_.units.size(), spec_.states.size()));
    for (const auto& p : spec_.periodic.entries) {
      state_index(p.key, p.line, "periodic." + p.key);
      if (!(p.number >= kMinPeriod && p.number <= kMaxPeriod))
        spec_.fail(p.line, "periodic." + p.key,
                   fmt::format("period must be in [{:g}, {:g}] (one turn, in the state's unit), "
                               "got {}",
                               kMinPeriod, kMaxPeriod, p.number));
    }
    for (const auto& p : spec_.parameters.entries) {
      declare(p.key, p.line, "parameters." + p.key);
      add_symbol(p.key);
    }
    for (const auto& d : spec_.derived.entries) {
      declare(d.key, d.line, "derived." + d.key);
      add_symbol(d.key);
    }
  }

  void add_symbol(const std::string& name) {
    const GiNaC::symbol s(name);
    symbols_.emplace(name, s);
    for (const char* prefix : {"old_", "new_"}) {
      const GiNaC::symbol prefixed(prefix + name);
      symbols_.emplace(prefix + name, prefixed);
      jump_scope_[prefix + name] = prefixed;
    }
    scope_[name] = s;
  }

  // The names a derived value may use: parameters and the derived values before it.
  GiNaC::symtab derived_scope(const std::string& key) const {
    GiNaC::symtab out;
    for (const auto& p : spec_.parameters.entries) out[p.key] = symbols_.at(p.key);
    for (const auto& d : spec_.derived.entries) {
      if (d.key == key) break;
      out[d.key] = symbols_.at(d.key);
    }
    return out;
  }

  GiNaC::ex parse(const std::string& text, const std::string& key, int line,
                  GiNaC::symtab scope) const {
    const std::string problem = internal::expression_text_problem(text);
    if (!problem.empty()) spec_.fail(line, key, "cannot parse " + problem);
    if (key.rfind("jump.", 0) == 0)
      for (const auto& s : states_) scope[s.get_name()] = s;
    GiNaC::parser reader(scope, /*strict=*/true);
    try {
      return reader(text);
    } catch (const std::exception& e) {
      const std::string why = first_line(e.what());
      // GiNaC: ... symbol "NAME" not found
      const size_t open = why.find("symbol \""), close = why.find("\" not found");
      if (open != std::string::npos && close != std::string::npos && close > open + 8)
        spec_.fail(
            line, key,
            fmt::format("unknown symbol '{}' in '{}'",
                        message_text(why.substr(open + 8, close - open - 8)), message_text(text)));
      spec_.fail(line, key, fmt::format("cannot parse '{}': {}", message_text(text), why));
    }
  }

  void parse_dynamics() {
    dynamics_.assign(states_.size(), GiNaC::ex(0));
    dynamics_line_.assign(states_.size(), 0);
    std::vector<bool> seen(states_.size(), false);
    for (const auto& e : spec_.dynamics.entries) {
      const auto it = std::find(spec_.states.begin(), spec_.states.end(), e.key);
      if (it == spec_.states.end())
        spec_.fail(e.line, "dynamics." + e.key,
                   fmt::format("wrong number of equations: '{}' is not a state (states: {})",
                               message_text(e.key), fmt::join(spec_.states, ", ")));
      const size_t i = it - spec_.states.begin();
      dynamics_[i] = parse(e.text, "dynamics." + e.key, e.line, scope_);
      dynamics_line_[i] = e.line;
      seen[i] = true;
    }
    for (size_t i = 0; i < states_.size(); ++i)
      if (!seen[i])
        spec_.fail(spec_.dynamics.line, "dynamics",
                   fmt::format("wrong number of equations: {} for {} states, none for '{}'",
                               spec_.dynamics.entries.size(), states_.size(), spec_.states[i]));
  }

  int state_index(const std::string& name, int line, const std::string& key) const {
    const auto it = std::find(spec_.states.begin(), spec_.states.end(), name);
    if (it == spec_.states.end())
      spec_.fail(line, key,
                 fmt::format("'{}' is not a state (states: {})", message_text(name),
                             fmt::join(spec_.states, ", ")));
    return static_cast<int>(it - spec_.states.begin());
  }

  void set_parameter(Values& params, const std::string& key, double value, int line,
                     const char* where) const {
    for (auto& p : params)
      if (p.name == key) {
        p.value = value;
        return;
      }
    std::vector<std::string> names;
    for (const auto& p : params) names.push_back(p.name);
    spec_.fail(line, std::string(where) + "." + key,
               fmt::format("'{}' is not a parameter (parameters: {})", message_text(key),
                           fmt::join(names, ", ")));
  }

  Values parameter_values(const std::vector<std::string>& overrides) const {
    Values params;
    for (const auto& p : spec_.parameters.entries) params.push_back({p.key, p.number});
    for (const auto& o : overrides) {
      const auto eq = o.find('=');
      const std::string key = o.substr(0, eq);
      double value = NAN;
      try {
        if (eq != std::string::npos) value = parse_decimal(o.substr(eq + 1), "override");
      } catch (const Error&) {
      }
      if (eq == std::string::npos || eq == 0 || !is_model_number(value))
        spec_.fail(spec_.parameters.line, "parameters",
                   fmt::format("override '{}' must be KEY=VALUE with VALUE {}", message_text(o),
                               kModelNumberRule));
      set_parameter(params, key, value, spec_.parameters.line, "override");
    }
    return params;
  }

  Values derived_values(const Values& params, const char* label) const {
    Values derived;
    for (size_t k = 0; k < derived_.size(); ++k) {
      const auto& entry = spec_.derived.entries[k];
      const std::string key = "derived." + entry.key;
      const GiNaC::ex e =
          substitute(derived_[k], substitution(params, derived, ""), entry.line, key, label);
      std::optional<double> v;
      try {
        v = internal::real_constant(e);
      } catch (const std::exception& error) {
        spec_.fail(
            entry.line, key,
            fmt::format("cannot evaluate in the {} stage: {}", label, first_line(error.what())));
      }
      if (!v || !is_model_number(*v))
        spec_.fail(entry.line, key,
                   fmt::format("'{}' is not a real number in the {} stage ({}a value is {})",
                               message_text(entry.text), label,
                               v ? fmt::format("got {:g}; ", *v) : "", kModelNumberRule));
      derived.push_back({entry.key, *v});
    }
    return derived;
  }

  // e with the stage's numbers in; GiNaC's and CLN's
  // errors (division by zero, floating point overflow...) become the file's.
  GiNaC::ex substitute(const GiNaC::ex& e, const GiNaC::lst& values, int line,
                       const std::string& key, const char* label) const {
    try {
      return e.subs(values);
    } catch (const std::exception& error) {
      spec_.fail(
          line, key,
          fmt::format("cannot evaluate in the {} stage: {}", label, first_line(error.what())));
    }
  }

  GiNaC::lst substitution(const Values& params, const Values& derived,
                          const std::string& prefix) const {
    GiNaC::lst out;
    for (const auto* list : {&params, &derived})
      for (const auto& v : *list) out.append(symbols_.at(prefix + v.name) == v.value);
    return out;
  }

  std::vector<StateInfo> state_info() const {
    std::vector<StateInfo> out;
    for (size_t i = 0; i < spec_.states.size(); ++i) {
      StateInfo info{spec_.states[i], spec_.units.empty() ? "" : spec_.units[i], std::nullopt};
      for (const auto& p : spec_.periodic.entries)
        if (p.key == info.name) info.period = p.number;
      out.push_back(std::move(info));
    }
    return out;
  }

  const ModelSpec& spec_;
  std::set<std::string> names_;
  std::map<std::string, GiNaC::symbol> symbols_;  // parameters, derived, and old_/new_ forms
  GiNaC::symtab scope_, jump_scope_;
  std::vector<GiNaC::symbol> states_;
  std::vector<GiNaC::ex> derived_, dynamics_;
  std::vector<int> dynamics_line_;
  std::map<size_t, GiNaC::ex> jump_;
  Values base_;
};

std::string format_vector(const Eigen::VectorXd& x) {
  return fmt::format("({})", fmt::join(x.data(), x.data() + x.size(), ", "));
}

}  // namespace

ModelFile ModelFile::load(const std::string& path, const std::vector<std::string>& overrides) {
  return from_spec(read_model_spec(path), overrides);
}

ModelFile ModelFile::from_spec(const ModelSpec& spec, const std::vector<std::string>& overrides) {
  const Builder builder(spec, overrides);
  ModelFile m;
  m.name_ = builder.model_name();
  m.description_ = spec.description;
  m.source_ = spec.source;
  m.pre_ = builder.stage({}, "pre-fault");
  if (spec.fault.present) m.fault_ = builder.stage(spec.fault, "fault");
  m.post_ = builder.stage(spec.post_fault, "post-fault");

  // Equilibria and stability first, so errors point at the file.
  const Eigen::VectorXd guess = builder.guess();
  const int line = spec.equilibrium.present ? spec.equilibrium.line : spec.dynamics.line;
  const char* key = spec.equilibrium.present ? "equilibrium" : "dynamics";
  for (const ExpressionSystem* s : {m.pre_.get(), m.post_.get()}) {
    const auto x = newton_equilibrium(*s, guess);
    if (!x)
      spec.fail(line, key,
                fmt::format("no equilibrium found for the {} by Newton from {} (give a closer "
                            "guess in [equilibrium])",
                            s->name(), format_vector(guess)));
    const Eigen::MatrixXd a = s->jacobian(*x);
    if (!a.allFinite())
      spec.fail(line, key,
                fmt::format("the linearisation of the {} at its equilibrium {} is not finite (a "
                            "derivative of the dynamics is infinite or undefined there)",
                            s->name(), format_vector(*x)));
    if (!is_hyperbolic(a))
      spec.fail(line, key,
                fmt::format("the equilibrium {} of the {} is not hyperbolic: eigenvalue {} of "
                            "its linearisation has |Re| < {:g}*max(1, |eigenvalue|), which does "
                            "not decide its stability",
                            format_vector(*x), s->name(), near_axis_eigenvalues_text(a),
                            kHyperbolicTolerance));
  }
  const Eigen::VectorXd sep = *newton_equilibrium(*m.post_, guess);
  const Eigen::MatrixXd a = m.post_->jacobian(sep);
  if (!is_hurwitz(a)) {
    spec.fail(spec.dynamics.line, "dynamics",
              fmt::format("the post-fault equilibrium {} is not asymptotically stable: its "
                          "linearisation has eigenvalues {} (not Hurwitz)",
                          format_vector(sep), eigenvalues_text(a)));
  }

  JumpMap jump;
  if (spec.jump.present) {
    std::map<std::pair<Stage, Stage>, ExpressionTape> tapes;
    const std::vector<std::pair<Stage, const ExpressionSystem*>> stages = {
        {Stage::kPreFault, m.pre_.get()},
        {Stage::kFault, m.fault_.get()},
        {Stage::kPostFault, m.post_.get()}};
    for (const auto& [from, a_system] : stages)
      for (const auto& [to, b_system] : stages)
        if (from != to && a_system && b_system)
          tapes[{from, to}] = builder.jump_tape(*a_system, *b_system);
    jump = [tapes](const Eigen::VectorXd& x, Stage from, Stage to) -> Eigen::VectorXd {
      const auto it = tapes.find({from, to});
      if (it == tapes.end()) return x;
      Eigen::VectorXd out(x.size());
      it->second.evaluate(x.data(), out.data());
      return out;
    };
  }
  m.scenario_ =
      std::make_shared<const FaultScenario>(m.pre_, m.fault_, m.post_, std::move(jump), guess);
  return m;
}

const ExpressionSystem& ModelFile::stage(Stage stage) const {
  switch (stage) {
    case Stage::kPreFault:
      return *pre_;
    case Stage::kFault:
      if (!fault_) throw Error(fmt::format("{}: the model has no [fault] stage", source_));
      return *fault_;
    case Stage::kPostFault:
      return *post_;
  }
  LYAPKIT_ASSERT(false);
  return *pre_;
}

TaylorSystem ModelFile::taylor(const TaylorOptions& options) const {
  return taylor_about(*post_, scenario_->post_fault_equilibrium(), options);
}

}  // namespace lyapkit
