#include "solvers/network/case_file.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "lib/error.h"

namespace lyapkit {

int PowerCase::bus_index(int id) const {
  for (size_t i = 0; i < buses.size(); ++i)
    if (buses[i].id == id) return static_cast<int>(i);
  return -1;
}

int PowerCase::gen_index(int id) const {
  for (size_t i = 0; i < gens.size(); ++i)
    if (gens[i].bus == id) return static_cast<int>(i);
  return -1;
}

namespace {

// One row of a matrix field with the line it starts on.
struct Row {
  int line = 0;
  std::vector<std::string> cells;
};

// The text of `line` before a '%' comment (a '%' inside a '...' string is kept).
std::string strip_comment(const std::string& line) {
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\'') quoted = !quoted;
    if (line[i] == '%' && !quoted) return line.substr(0, i);
  }
  return line;
}

void split_rows(const std::string& text, int line, std::vector<Row>* rows) {
  std::stringstream pieces(text);
  for (std::string piece; std::getline(pieces, piece, ';');) {
    for (char& c : piece)
      if (c == ',' || c == '\t') c = ' ';
    std::stringstream cells(piece);
    Row row{line, {}};
    for (std::string cell; cells >> cell;) row.cells.push_back(cell);
    if (!row.cells.empty()) rows->push_back(row);
  }
}

// The scalar and matrix fields of a case: mpc.NAME = value; and mpc.NAME = [ rows ];
struct Fields {
  std::map<std::string, std::pair<int, std::string>> scalars;  // name -> (line, text)
  std::map<std::string, std::pair<int, std::vector<Row>>> matrices;
};

Fields scan_fields(const std::string& text, const std::string& source) {
  static const std::regex assignment(R"(^\s*mpc\.(\w+)\s*=\s*(.*)$)");
  Fields fields;
  std::stringstream lines(text);
  std::string name;  // the matrix being read, if any
  char close = 0;    // its closing bracket
  int start = 0;
  std::vector<Row>* rows = nullptr;  // null while skipping a field lyapkit does not use
  std::vector<Row> ignored;
  int number = 0;
  for (std::string raw; std::getline(lines, raw);) {
    ++number;
    std::string line = strip_comment(raw);
    if (close == 0) {
      std::smatch m;
      if (!std::regex_match(line, m, assignment)) continue;
      name = m[1].str();
      std::string value = m[2].str();
      const auto open = value.find_first_not_of(" \t");
      if (open != std::string::npos && (value[open] == '[' || value[open] == '{')) {
        close = value[open] == '[' ? ']' : '}';
        start = number;
        if (close == ']') fields.matrices[name] = {number, {}};  // a repeated field replaces
        rows = close == ']' ? &fields.matrices[name].second : &ignored;
        line = value.substr(open + 1);
      } else {
        const auto semicolon = value.find(';');
        fields.scalars[name] = {number, value.substr(0, semicolon)};
        continue;
      }
    }
    const auto end = line.find(close);
    split_rows(line.substr(0, end), number, rows);
    if (end != std::string::npos) close = 0;
  }
  if (close != 0)
    throw Error(fmt::format("network: {} line {}: mpc.{} is not closed with '{}'", source, start,
                            name, close));
  return fields;
}

double number(const std::string& text, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw Error(fmt::format("network: {}: expected a finite number, got '{}'", where, text));
  return v;
}

// Reads the matrix field `name` with at least `columns` columns; `column_names` name the
// columns lyapkit reads (1-based, MATPOWER's names).
class MatrixReader {
 public:
  MatrixReader(const Fields& fields, const std::string& source, const std::string& name,
               size_t columns)
      : source_(source), name_(name) {
    const auto it = fields.matrices.find(name);
    if (it == fields.matrices.end() || it->second.second.empty())
      throw Error(fmt::format("network: {}: mpc.{} is missing or empty", source, name));
    rows_ = &it->second.second;
    for (size_t r = 0; r < rows_->size(); ++r)
      if ((*rows_)[r].cells.size() < columns)
        throw Error(fmt::format("network: {} line {}: mpc.{} row {} has {} columns, needs {}",
                                source, (*rows_)[r].line, name, r + 1, (*rows_)[r].cells.size(),
                                columns));
  }
  size_t rows() const { return rows_->size(); }
  int line(size_t row) const { return (*rows_)[row].line; }
  std::string where(size_t row, int column, const char* field) const {
    return fmt::format("{} line {}: mpc.{} row {} column {} ({})", source_, line(row), name_,
                       row + 1, column, field);
  }
  double get(size_t row, int column, const char* field) const {
    return number((*rows_)[row].cells[column - 1], where(row, column, field));
  }
  int integer(size_t row, int column, const char* field) const {
    const double v = get(row, column, field);
    if (v != std::floor(v) || std::abs(v) > 1e9)
      throw Error(
          fmt::format("network: {}: expected an integer, got {}", where(row, column, field), v));
    return static_cast<int>(v);
  }
  // A magnitude in p.u. that must be > 0 (VM, VG).
  double positive_pu(size_t row, int column, const char* field) const {
    const double v = get(row, column, field);
    if (v <= 0)
      throw Error(
          fmt::format("network: {}: must be > 0 p.u., got {}", where(row, column, field), v));
    return v;
  }

 private:
  std::string source_, name_;
  const std::vector<Row>* rows_ = nullptr;
};

}  // namespace

PowerCase parse_matpower_case(const std::string& text, const std::string& source) {
  const Fields fields = scan_fields(text, source);
  PowerCase pc;
  pc.source = source;
  const auto base = fields.scalars.find("baseMVA");
  if (base == fields.scalars.end())
    throw Error(fmt::format("network: {}: mpc.baseMVA is missing", source));
  const std::string base_where = fmt::format("{} line {}: mpc.baseMVA", source, base->second.first);
  pc.base_mva =
      number(std::regex_replace(base->second.second, std::regex(R"(^\s+|\s+$)"), ""), base_where);
  if (pc.base_mva <= 0)
    throw Error(fmt::format("network: {}: must be > 0 MVA, got {}", base_where, pc.base_mva));

  const MatrixReader bus(fields, source, "bus", 13);
  std::set<int> ids;
  int slacks = 0;
  for (size_t r = 0; r < bus.rows(); ++r) {
    CaseBus b;
    b.id = bus.integer(r, 1, "BUS_I");
    if (b.id <= 0 || !ids.insert(b.id).second)
      throw Error(fmt::format("network: {}: bus number {} must be positive and unique",
                              bus.where(r, 1, "BUS_I"), b.id));
    const int type = bus.integer(r, 2, "BUS_TYPE");
    if (type < 1 || type > 3)
      throw Error(fmt::format("network: {}: must be 1 (PQ), 2 (PV) or 3 (slack), got {}",
                              bus.where(r, 2, "BUS_TYPE"), type));
    b.type = static_cast<BusType>(type);
    slacks += b.type == BusType::kSlack;
    b.pd = bus.get(r, 3, "PD");
    b.qd = bus.get(r, 4, "QD");
    b.gs = bus.get(r, 5, "GS");
    b.bs = bus.get(r, 6, "BS");
    b.vm = bus.positive_pu(r, 8, "VM");
    b.va = bus.get(r, 9, "VA");
    b.base_kv = bus.get(r, 10, "BASE_KV");
    pc.buses.push_back(b);
  }
  if (slacks != 1)
    throw Error(
        fmt::format("network: {} line {}: mpc.bus needs exactly one slack bus (type 3), "
                    "found {}",
                    source, bus.line(0), slacks));

  const MatrixReader gen(fields, source, "gen", 10);
  for (size_t r = 0; r < gen.rows(); ++r) {
    CaseGen g;
    g.bus = gen.integer(r, 1, "GEN_BUS");
    if (pc.bus_index(g.bus) < 0)
      throw Error(
          fmt::format("network: {}: bus {} is not in mpc.bus", gen.where(r, 1, "GEN_BUS"), g.bus));
    g.pg = gen.get(r, 2, "PG");
    g.qg = gen.get(r, 3, "QG");
    g.vg = gen.positive_pu(r, 6, "VG");
    if (gen.get(r, 8, "GEN_STATUS") <= 0) continue;
    if (pc.gen_index(g.bus) >= 0)
      throw Error(fmt::format("network: {}: a second generator at bus {} is not supported",
                              gen.where(r, 1, "GEN_BUS"), g.bus));
    pc.gens.push_back(g);
  }

  const MatrixReader branch(fields, source, "branch", 11);
  for (size_t r = 0; r < branch.rows(); ++r) {
    CaseBranch br;
    br.from = branch.integer(r, 1, "F_BUS");
    br.to = branch.integer(r, 2, "T_BUS");
    for (const auto& [id, column, field] :
         {std::tuple{br.from, 1, "F_BUS"}, std::tuple{br.to, 2, "T_BUS"}})
      if (pc.bus_index(id) < 0)
        throw Error(fmt::format("network: {}: bus {} is not in mpc.bus",
                                branch.where(r, column, field), id));
    if (br.from == br.to)
      throw Error(fmt::format("network: {}: a branch must join two different buses, got {} to {}",
                              branch.where(r, 2, "T_BUS"), br.from, br.to));
    br.r = branch.get(r, 3, "BR_R");
    br.x = branch.get(r, 4, "BR_X");
    br.b = branch.get(r, 5, "BR_B");
    br.ratio = branch.get(r, 9, "TAP");
    br.shift_deg = branch.get(r, 10, "SHIFT");
    if (std::hypot(br.r, br.x) == 0)
      throw Error(fmt::format("network: {}: the series impedance r + jx must be non-zero",
                              branch.where(r, 4, "BR_X")));
    if (br.ratio < 0)
      throw Error(fmt::format("network: {}: must be >= 0 (0 = no transformer), got {}",
                              branch.where(r, 9, "TAP"), br.ratio));
    if (branch.get(r, 11, "BR_STATUS") <= 0) continue;
    pc.branches.push_back(br);
  }
  return pc;
}

PowerCase read_matpower_case(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw Error(
        fmt::format("network: cannot read case file '{}' (missing or not a regular file)", path));
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof())
    throw Error(fmt::format("network: cannot read case file '{}'", path));
  return parse_matpower_case(text.str(), path);
}

}  // namespace lyapkit
