#include "symbolic/model/expression_tape.h"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include "lib/error.h"
#include "symbolic/model/canonical_text_internal.h"
#include "symbolic/model/expression_tape_internal.h"
#include "symbolic/model/real_constant_internal.h"

namespace lyapkit {

ExpressionTape::ExpressionTape(int inputs, std::vector<Instruction> code, std::vector<int> outputs)
    : inputs_(inputs), code_(std::move(code)), outputs_(std::move(outputs)) {}

void ExpressionTape::evaluate(const double* in, double* out) const {
  constexpr size_t kStackSlots = 256;
  double stack_slots[kStackSlots];
  std::vector<double> heap_slots;
  double* s = stack_slots;
  if (code_.size() > kStackSlots) {
    heap_slots.resize(code_.size());
    s = heap_slots.data();
  }
  for (size_t i = 0; i < code_.size(); ++i) {
    const Instruction& k = code_[i];
    switch (k.op) {
      case Op::kInput:
        s[i] = in[k.a];
        break;
      case Op::kConst:
        s[i] = k.c;
        break;
      case Op::kAdd:
        s[i] = s[k.a] + s[k.b];
        break;
      case Op::kSub:
        s[i] = s[k.a] - s[k.b];
        break;
      case Op::kMul:
        s[i] = s[k.a] * s[k.b];
        break;
      case Op::kDiv:
        s[i] = s[k.a] / s[k.b];
        break;
      case Op::kNeg:
        s[i] = -s[k.a];
        break;
      case Op::kPow:
        s[i] = std::pow(s[k.a], s[k.b]);
        break;
      case Op::kSqrt:
        s[i] = std::sqrt(s[k.a]);
        break;
      case Op::kSin:
        s[i] = std::sin(s[k.a]);
        break;
      case Op::kCos:
        s[i] = std::cos(s[k.a]);
        break;
      case Op::kTan:
        s[i] = std::tan(s[k.a]);
        break;
      case Op::kExp:
        s[i] = std::exp(s[k.a]);
        break;
      case Op::kLog:
        s[i] = std::log(s[k.a]);
        break;
      case Op::kSinh:
        s[i] = std::sinh(s[k.a]);
        break;
      case Op::kCosh:
        s[i] = std::cosh(s[k.a]);
        break;
      case Op::kTanh:
        s[i] = std::tanh(s[k.a]);
        break;
      case Op::kAsin:
        s[i] = std::asin(s[k.a]);
        break;
      case Op::kAcos:
        s[i] = std::acos(s[k.a]);
        break;
      case Op::kAtan:
        s[i] = std::atan(s[k.a]);
        break;
      case Op::kAtan2:
        s[i] = std::atan2(s[k.a], s[k.b]);
        break;
      case Op::kAbs:
        s[i] = std::abs(s[k.a]);
        break;
    }
  }
  for (size_t o = 0; o < outputs_.size(); ++o) out[o] = s[outputs_[o]];
}

namespace {

using Op = ExpressionTape::Op;

class Compiler {
 public:
  Compiler(const std::vector<GiNaC::symbol>& inputs, const std::string& where) : where_(where) {
    for (size_t i = 0; i < inputs.size(); ++i) input_index_[inputs[i]] = static_cast<int>(i);
  }

  int compile(const GiNaC::ex& e) {
    const auto found = memo_.find(e);
    if (found != memo_.end()) return found->second;
    const int slot = translate(e);
    memo_.emplace(e, slot);
    return slot;
  }

  std::vector<ExpressionTape::Instruction> code;

 private:
  int emit(Op op, int a = 0, int b = 0, double c = 0.0) {
    code.push_back({op, a, b, c});
    return static_cast<int>(code.size()) - 1;
  }
  int constant(double c) {
    const auto found = constants_.find(c);
    if (found != constants_.end()) return found->second;
    const int slot = emit(Op::kConst, 0, 0, c);
    constants_.emplace(c, slot);
    return slot;
  }

  // x^n for an integer n ≥ 1 by binary powering.
  int integer_power(int base, long n) {
    if (n == 1) return base;
    const int half = integer_power(base, n / 2);
    const int square = emit(Op::kMul, half, half);
    return n % 2 ? emit(Op::kMul, square, base) : square;
  }

  // A constant subexpression (no inputs) folds to its value.
  bool is_constant(const GiNaC::ex& e) const {
    for (const auto& [symbol, index] : input_index_)
      if (e.has(symbol)) return false;
    return true;
  }

  int translate(const GiNaC::ex& e) {
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      const auto found = input_index_.find(e);
      if (found == input_index_.end())
        throw Error(fmt::format("{}: unknown symbol '{}'", where_, fmt::streamed(e)));
      return emit(Op::kInput, found->second);
    }
    if (is_constant(e)) {
      const std::optional<double> v = internal::real_constant(e);
      if (!v)
        throw Error(fmt::format(
            "{}: '{}' is not a real number of a double's range (magnitude at most {:g}, and so "
            "is each part of it; exp, sinh, cosh, tanh of at most 709)",
            where_, fmt::streamed(e), std::numeric_limits<double>::max()));
      return constant(*v);
    }
    // Sums and products in canonical operand order, so the rounding is the same in every run.
    if (GiNaC::is_a<GiNaC::add>(e)) {
      const std::vector<GiNaC::ex> terms = canonical_.operands(e);
      int sum = compile(terms[0]);
      for (size_t i = 1; i < terms.size(); ++i) sum = emit(Op::kAdd, sum, compile(terms[i]));
      return sum;
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      // Factors with negative integer exponents form one denominator.
      int numerator = -1, denominator = -1;
      for (const GiNaC::ex& f : canonical_.operands(e)) {
        const bool inverse = GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
                             GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_integer() &&
                             GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative();
        int& product = inverse ? denominator : numerator;
        const int slot = compile(inverse ? GiNaC::pow(f.op(0), -f.op(1)) : f);
        product = product < 0 ? slot : emit(Op::kMul, product, slot);
      }
      if (numerator < 0) numerator = constant(1.0);
      return denominator < 0 ? numerator : emit(Op::kDiv, numerator, denominator);
    }
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const int base = compile(e.op(0));
      const GiNaC::ex& exponent = e.op(1);
      if (GiNaC::is_a<GiNaC::numeric>(exponent)) {
        const GiNaC::numeric n = GiNaC::ex_to<GiNaC::numeric>(exponent);
        if (n.is_integer() && n.is_pos_integer() && n.to_long() <= 64)
          return integer_power(base, n.to_long());
        if (n.is_integer() && n.is_negative() && n.to_long() >= -64)
          return emit(Op::kDiv, constant(1.0), integer_power(base, -n.to_long()));
        if (n == GiNaC::numeric(1, 2)) return emit(Op::kSqrt, base);
      }
      return emit(Op::kPow, base, compile(exponent));
    }
    if (GiNaC::is_a<GiNaC::function>(e)) return function(e);
    throw Error(fmt::format("{}: cannot evaluate '{}'", where_, fmt::streamed(e)));
  }

  int function(const GiNaC::ex& e) {
    static const std::map<std::string, Op> kUnary = {
        {"sin", Op::kSin},   {"cos", Op::kCos},   {"tan", Op::kTan},   {"exp", Op::kExp},
        {"log", Op::kLog},   {"sinh", Op::kSinh}, {"cosh", Op::kCosh}, {"tanh", Op::kTanh},
        {"asin", Op::kAsin}, {"acos", Op::kAcos}, {"atan", Op::kAtan}, {"abs", Op::kAbs}};
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    const auto unary = kUnary.find(name);
    if (unary != kUnary.end() && e.nops() == 1) return emit(unary->second, compile(e.op(0)));
    if (name == "atan2" && e.nops() == 2)
      return emit(Op::kAtan2, compile(e.op(0)), compile(e.op(1)));
    throw Error(
        fmt::format("{}: function '{}' is not supported (use + - * / ^ sin cos tan exp "
                    "log sqrt sinh cosh tanh asin acos atan atan2 abs)",
                    where_, name));
  }

  std::string where_;
  std::map<GiNaC::ex, int, GiNaC::ex_is_less> input_index_, memo_;
  std::map<double, int> constants_;
  internal::CanonicalText canonical_;
};

}  // namespace

ExpressionTape compile_tape(const std::vector<GiNaC::ex>& outputs,
                            const std::vector<GiNaC::symbol>& inputs, const std::string& where) {
  Compiler compiler(inputs, where);
  std::vector<int> slots;
  for (const auto& e : outputs) slots.push_back(compiler.compile(e));
  return ExpressionTape(static_cast<int>(inputs.size()), std::move(compiler.code),
                        std::move(slots));
}

}  // namespace lyapkit
