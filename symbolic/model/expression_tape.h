// Expressions compiled once to a flat instruction tape for fast double evaluation (a model
// file's right-hand side, Jacobian and jump map): no GiNaC in the evaluation loop.
#pragma once

#include <cstdint>
#include <vector>

namespace lyapkit {

class ExpressionTape {
 public:
  ExpressionTape() = default;

  int inputs() const { return inputs_; }
  int outputs() const { return static_cast<int>(outputs_.size()); }
  int instructions() const { return static_cast<int>(code_.size()); }
  // out[0..outputs()) = the expressions at in[0..inputs()). Thread-safe; never throws (a value
  // outside a function's domain gives NaN or inf, as the C library does).
  void evaluate(const double* in, double* out) const;

  enum class Op : std::uint8_t {
    kInput,
    kConst,
    kAdd,
    kSub,
    kMul,
    kDiv,
    kNeg,
    kPow,
    kSqrt,
    kSin,
    kCos,
    kTan,
    kExp,
    kLog,
    kSinh,
    kCosh,
    kTanh,
    kAsin,
    kAcos,
    kAtan,
    kAtan2,
    kAbs
  };
  // Slot i of the evaluation holds the result of code_[i]; a and b are earlier slots (or the
  // input index for kInput), c the constant of kConst.
  struct Instruction {
    Op op;
    int a = 0, b = 0;
    double c = 0.0;
  };
  // Used by the compiler (symbolic/model/expression_tape_internal.h).
  ExpressionTape(int inputs, std::vector<Instruction> code, std::vector<int> outputs);
  // The instructions and the slot of each output, for other arithmetics (solvers/certify_n's
  // ball evaluation).
  const std::vector<Instruction>& code() const { return code_; }
  const std::vector<int>& output_slots() const { return outputs_; }

 private:
  int inputs_ = 0;
  std::vector<Instruction> code_;
  std::vector<int> outputs_;  // slot of each output
};

}  // namespace lyapkit
