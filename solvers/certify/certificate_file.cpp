#include "solvers/certify/certificate_file.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "lib/atomic_file.h"
#include "lib/error.h"
#include "lib/gfl/params.h"
#include "lib/poly/two_variable_internal.h"

namespace lyapkit {

namespace {

// A double's exact bits, as text.
std::string bits(double v) {
  std::uint64_t u = 0;
  std::memcpy(&u, &v, sizeof u);
  return fmt::format("{:016x}", u);
}

std::string fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return fmt::format("fnv1a64:{:016x}", h);
}

using nlohmann::json;

// The field `key` of object j, of the type `check` accepts, or Error naming it.
template <class Check>
const json& field(const json& j, const char* key, const char* want, Check check,
                  const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw Error(fmt::format("{}: field '{}' is missing", where, key));
  if (!check(*it)) throw Error(fmt::format("{}: field '{}' must be {}", where, key, want));
  return *it;
}

bool is_count(const json& v) {
  return v.is_number_integer() && v.get<long long>() >= 0 &&
         v.get<long long>() <= std::numeric_limits<int>::max();
}

}  // namespace

std::string gfl_fingerprint(const Polynomial& V) {
  const Polynomial2 dense = dense2(V, "certificate");
  std::string s = fmt::format("V2 degree {}\n", dense.degree());
  for (const auto& t : dense.terms()) s += fmt::format("{} {} {}\n", t.i, t.j, bits(t.value));
  return fnv1a64(s);
}

std::string fingerprint(const Polynomial& V) {
  std::string s = fmt::format("VN {} variables\n", V.dimension());
  for (const auto& t : V.terms()) {
    for (int a : t.alpha) s += fmt::format("{} ", a);
    s += bits(t.value) + "\n";
  }
  return fnv1a64(s);
}

std::string fingerprint(const GflModel& model) {
  std::string s = "built-in gfl\n";
  for (const ParamInfo& p : param_table())
    s += fmt::format("{} {}\n", p.key, bits(model.params().*p.member));
  return fnv1a64(s);
}

std::string fingerprint(const ModelFile& model) {
  // The file's text and the post-fault stage's parameter values (overrides applied) determine
  // its dynamics; GiNaC's printed equations do not serve: their term order varies between runs.
  std::ifstream in(model.source());
  if (!in)
    throw Error(fmt::format("certificate: cannot read model {}'s file {} for its fingerprint",
                            model.name(), model.source()));
  std::stringstream text;
  text << in.rdbuf();
  std::string s = "model file\n" + text.str() + "\npost-fault parameters\n";
  for (const NamedValue& v : model.stage(Stage::kPostFault).parameters())
    s += fmt::format("{} {}\n", v.name, bits(v.value));
  return fnv1a64(s);
}

void write_certificate(const std::string& path, const std::string& subject, const CertifyResult& r,
                       const std::string& v_fingerprint, const std::string& dynamics_fingerprint,
                       const std::string& what) {
  if (!r.c_certified)
    throw Error(fmt::format("{}: no level is certified ({}), so there is no proof to write to {}",
                            what, r.message, path));
  const CellGrid& b = r.best.cells;
  std::string cells(b.in.size(), '0');
  for (size_t k = 0; k < b.in.size(); ++k)
    if (b.in[k]) cells[k] = '1';
  const json j = {{"format", kCertificateFormat},
                  {"version", kCertificateVersion},
                  {"subject", subject},
                  {"v_fingerprint", v_fingerprint},
                  {"dynamics_fingerprint", dynamics_fingerprint},
                  {"c_certified", *r.c_certified},
                  {"proofs", r.proofs},
                  {"boxes", r.best.boxes},
                  {"depth", r.best.depth},
                  {"grid", {{"min", b.min}, {"h", b.h}, {"n", b.n}}},
                  {"cells", cells}};
  write_file_atomically(path, j.dump(1) + "\n", what);
}

StoredCertificate read_certificate(const std::string& path, const std::string& what) {
  const std::string where = what + " " + path;
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot read the file", where));
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    throw Error(fmt::format("{}: not JSON ({})", where, e.what()));
  }
  if (!j.is_object()) throw Error(fmt::format("{}: not a JSON object", where));
  const auto is_string = [](const json& v) { return v.is_string(); };
  if (field(j, "format", "a string", is_string, where) != kCertificateFormat)
    throw Error(fmt::format("{}: field 'format' must be \"{}\"", where, kCertificateFormat));
  if (field(
          j, "version", "an integer", [](const json& v) { return v.is_number_integer(); }, where) !=
      kCertificateVersion)
    throw Error(fmt::format("{}: field 'version' must be {}", where, kCertificateVersion));
  StoredCertificate s;
  s.subject = field(j, "subject", "a string", is_string, where).get<std::string>();
  s.v_fingerprint = field(j, "v_fingerprint", "a string", is_string, where).get<std::string>();
  s.dynamics_fingerprint =
      field(j, "dynamics_fingerprint", "a string", is_string, where).get<std::string>();
  CertifyResult& r = s.result;
  r.c_certified =
      field(
          j, "c_certified", "a finite number > 0",
          [](const json& v) {
            return v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() > 0;
          },
          where)
          .get<double>();
  r.level = *r.c_certified;
  r.certified = r.best.certified = true;
  r.decision = CertifyDecision::kCertified;
  r.best.level = *r.c_certified;
  r.proofs = field(j, "proofs", "an integer >= 0", is_count, where).get<int>();
  r.best.boxes = field(j, "boxes", "an integer >= 0", is_count, where).get<long>();
  r.best.depth = field(j, "depth", "an integer >= 0", is_count, where).get<int>();
  const json& grid = field(
      j, "grid", "an object", [](const json& v) { return v.is_object(); }, where);
  const std::string grid_where = where + ": grid";
  const auto numbers = [](bool positive) {
    return [positive](const json& v) {
      if (!v.is_array() || v.empty() || v.size() > kMaxCertifyStates) return false;
      for (const json& x : v)
        if (!x.is_number() || !std::isfinite(x.get<double>()) ||
            (positive && !(x.get<double>() > 0)))
          return false;
      return true;
    };
  };
  const char* states = "of 1..3 numbers (one per state)";
  CellGrid& b = r.best.cells;
  b.min = field(grid, "min", fmt::format("a list {}", states).c_str(), numbers(false), grid_where)
              .get<std::vector<double>>();
  b.h = field(grid, "h", fmt::format("a list {}, each > 0", states).c_str(), numbers(true),
              grid_where)
            .get<std::vector<double>>();
  b.n = field(
            grid, "n", fmt::format("a list {}, integers >= 1", states).c_str(),
            [&](const json& v) {
              if (!numbers(true)(v)) return false;
              for (const json& x : v)
                if (!x.is_number_integer() || x.get<long long>() > (1 << 20)) return false;
              return true;
            },
            grid_where)
            .get<std::vector<int>>();
  if (b.min.size() != b.n.size() || b.h.size() != b.n.size())
    throw Error(
        fmt::format("{}: fields 'min', 'h' and 'n' must have one number per state, got "
                    "{}, {} and {}",
                    grid_where, b.min.size(), b.h.size(), b.n.size()));
  size_t count = 1;
  for (int m : b.n) count *= static_cast<size_t>(m);
  if (count > (size_t{1} << 28))
    throw Error(
        fmt::format("{}: field 'n' gives {} cells, more than any proof makes", grid_where, count));
  const std::string cells = field(j, "cells", "a string of '0' and '1'", is_string, where);
  if (cells.size() != count || cells.find_first_not_of("01") != std::string::npos ||
      cells.find('1') == std::string::npos)
    throw Error(fmt::format(
        "{}: field 'cells' must be {} characters '0' or '1' (the grid's cells), at least one "
        "'1'; got {} characters",
        where, count, cells.size()));
  b.in.assign(count, 0);
  for (size_t k = 0; k < count; ++k) b.in[k] = cells[k] == '1';
  r.proof = r.best;
  return s;
}

namespace {

CertifyResult add_stored(EvaluatorSpec& spec, const std::string& v_fingerprint,
                         const std::string& dynamics_fingerprint, const StoredCertificate& stored,
                         const std::string& path) {
  if (stored.dynamics_fingerprint != dynamics_fingerprint)
    throw Error(fmt::format(
        "codegen --certificate {}: made for other dynamics ({}; fingerprint {}, this model's {}): "
        "another model or parameter; prove again with certify",
        path, stored.subject, stored.dynamics_fingerprint, dynamics_fingerprint));
  if (stored.v_fingerprint != v_fingerprint)
    throw Error(fmt::format(
        "codegen --certificate {}: made for another V ({}; fingerprint {}, this V's {}): another "
        "method, --degree, --phi or arithmetic; prove again with certify",
        path, stored.subject, stored.v_fingerprint, v_fingerprint));
  add_certified_region(spec, stored.result);
  return stored.result;
}

}  // namespace

CertifyResult add_stored_region(const GflModel& model, EvaluatorSpec& spec,
                                const StoredCertificate& stored, const std::string& path) {
  return add_stored(spec, gfl_fingerprint(spec.V), fingerprint(model), stored, path);
}

CertifyResult add_stored_region(const ModelFile& model, EvaluatorSpec& spec,
                                const StoredCertificate& stored, const std::string& path) {
  return add_stored(spec, fingerprint(spec.V), fingerprint(model), stored, path);
}

}  // namespace lyapkit
