// The model interface: an autonomous system ẋ = F(x) with named states and parameters
// (System), and a fault scenario of three such stages with the jump map applied at each
// switching instant (FaultScenario). The built-in GFL model (lib/gfl/gfl_system.h) and every
// model file (symbolic/model/model_file.h) are Systems.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lyapkit {

// The three stages of a fault scenario.
enum class Stage { kPreFault, kFault, kPostFault };
const char* stage_name(Stage stage);  // "pre-fault", "fault", "post-fault"

struct StateInfo {
  std::string name;
  std::string unit;              // may be empty
  std::optional<double> period;  // a periodic state (δ of the GFL PLL: 2π)
};

// A named number of a stage: a parameter, or a derived value computed from them.
struct NamedValue {
  std::string name;
  double value;
};

// The closed form of a swing-type 2-state system (paper eq. (3)): dx1/dt = x2,
// dx2/dt = P_m − P_e sin(x1 − θ1) − D cos(x1 − θ1) x2. A System that has it offers it
// (System::swing_form) to the closed-form kernels, e.g. classify's box capture.
struct SwingForm {
  double Pm = 0, Pe = 0, D = 0, theta1 = 0;

  // The right-hand side at (x1, x2). T needs +, −, * with double and sin/cos found by
  // argument-dependent lookup or std:: (double, or GiNaC::ex for the Taylor expansion).
  template <class T>
  std::array<T, 2> rhs(const T& x1, const T& x2) const {
    using std::cos;
    using std::sin;
    const T a = x1 - theta1;
    return {x2, Pm - Pe * sin(a) - D * cos(a) * x2};
  }
};

class ExpressionTape;  // symbolic/model/expression_tape.h (model files)

// F compiled to tapes, where a model has them (a model file's stage, ExpressionSystem): what the
// interval prover (solvers/certify) evaluates in balls when the model has no SwingForm. The tapes
// must be exactly the F of the System's rhs(): what they prove is what it simulates.
class TapeForm {
 public:
  // F (output i: F_i) and ∂F/∂x (output i·n + j: ∂F_i/∂x_j).
  virtual const ExpressionTape& rhs_tape() const = 0;
  virtual const ExpressionTape& jacobian_tape() const = 0;
  // ∂²F_i/∂x_j∂x_k at output (i·n + j)·n + k, compiled on each call (a proof needs it once).
  virtual ExpressionTape second_derivative_tape() const = 0;

 protected:
  ~TapeForm() = default;
};

class System {
 public:
  virtual ~System() = default;

  const std::string& name() const { return name_; }
  int dimension() const { return static_cast<int>(states_.size()); }
  const std::vector<StateInfo>& states() const { return states_; }
  // The parameters of this stage (after overrides), and the values derived from them.
  const std::vector<NamedValue>& parameters() const { return parameters_; }
  const std::vector<NamedValue>& derived() const { return derived_; }
  // The value of a parameter or derived value; throws Error naming the system for an unknown
  // name.
  double value_of(const std::string& name) const;

  // dx/dt = F(x); x and dx hold dimension() numbers. Never throws; may return non-finite
  // values outside the model's domain (log of a negative number...).
  virtual void rhs(const double* x, double* dx) const = 0;
  // Throws Error if x.size() != dimension().
  Eigen::VectorXd rhs(const Eigen::VectorXd& x) const;
  // ∂F/∂x at x; throws Error if x.size() != dimension().
  virtual Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const = 0;
  // The stable equilibrium in closed form, where the model has one (the GFL's δ_s).
  virtual std::optional<Eigen::VectorXd> closed_form_equilibrium() const { return std::nullopt; }
  // F in the swing form (SwingForm), where the model is one (the GFL's stages); else empty. It
  // must be exactly the F of rhs(): classify decides fates and the interval prover certifies
  // with it.
  virtual std::optional<SwingForm> swing_form() const { return std::nullopt; }
  // F as compiled tapes (TapeForm), where the model has them; else null.
  virtual const TapeForm* tape_form() const { return nullptr; }
  // Throws Error naming `where` unless x has dimension() numbers.
  void require_state(const Eigen::VectorXd& x, const char* where) const;

 protected:
  System(std::string name, std::vector<StateInfo> states, std::vector<NamedValue> parameters,
         std::vector<NamedValue> derived);

 private:
  std::string name_;
  std::vector<StateInfo> states_;
  std::vector<NamedValue> parameters_, derived_;
};

// The product of the states' units, "u1*u2*…", dimensionless states left out ("1" when every
// state is dimensionless): the unit of a volume (for 2 states an area) of states.
std::string volume_unit(const System& system);
// " UNIT" to print after a number, or "" for the dimensionless unit "1" (or none).
std::string unit_suffix(const std::string& unit);

struct NewtonOptions {
  int max_iterations = 100;
  double tolerance = 1e-12;  // max |F_i(x)| accepted as an equilibrium
};

// An equilibrium by damped Newton from `guess` (backtracking on |F|); empty when Newton does
// not converge, meets a singular Jacobian or leaves the finite numbers. Throws Error for a
// guess of the wrong size or invalid options.
std::optional<Eigen::VectorXd> newton_equilibrium(const System& system,
                                                  const Eigen::VectorXd& guess,
                                                  const NewtonOptions& options = {});

// The system's equilibrium: closed form if it has one, else Newton from `guess`. Throws Error
// naming the system if none is found.
Eigen::VectorXd find_equilibrium(const System& system, const Eigen::VectorXd& guess);

// Every eigenvalue of a has a negative real part.
bool is_hurwitz(const Eigen::MatrixXd& a);
// An eigenvalue λ of an equilibrium's linearisation counts as on the imaginary axis when
// |Re λ| < kHyperbolicTolerance·max(1, |λ|) (time in the model's unit): relative to the
// eigenvalue's own size, so that a slow mode beside a fast one (a stiff model) is decided, and
// absolute for slow ones. Newton stops at |F| <= 1e-12 (NewtonOptions), where a double root of F
// (a saddle-node, the SMIB at P_m = P_max) leaves Re λ ~ 1e-6 and a triple one (x' = -x^3)
// ~ 1e-8: the tolerance sits two orders above the first; the shipped models' smallest ratio
// |Re λ|/max(1, |λ|) is 0.05.
inline constexpr double kHyperbolicTolerance = 1e-4;
// a is finite and no eigenvalue of it is on the imaginary axis (above).
bool is_hyperbolic(const Eigen::MatrixXd& a);
// The eigenvalues on the imaginary axis (above), as eigenvalues_text writes them.
std::string near_axis_eigenvalues_text(const Eigen::MatrixXd& a);
// a's eigenvalues as text for messages: "-1.5+2i, -1.5-2i".
std::string eigenvalues_text(const Eigen::MatrixXd& a);
// P of the Lyapunov equation aᵀP + Pa = −q (symmetric, positive definite for a Hurwitz a and a
// symmetric positive definite q). Throws Error naming `where` unless a is square and Hurwitz
// and q has a's size.
Eigen::MatrixXd lyapunov_matrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& q,
                                const char* where);

// x⁺ = jump(x⁻, from, to) at the switch from stage `from` to stage `to`.
using JumpMap = std::function<Eigen::VectorXd(const Eigen::VectorXd&, Stage from, Stage to)>;

// Pre-fault, fault and post-fault stages of one model (the same states), and the jump map.
class FaultScenario {
 public:
  // `fault` may be null (a model without a fault: no CCT); `jump` may be empty (states are
  // continuous). Finds the pre- and post-fault equilibria with find_equilibrium from `guess`
  // and requires a Hurwitz post-fault linearisation. Throws Error for stages of different
  // dimensions, a missing equilibrium, or a non-Hurwitz post-fault SEP.
  FaultScenario(std::shared_ptr<const System> pre_fault, std::shared_ptr<const System> fault,
                std::shared_ptr<const System> post_fault, JumpMap jump,
                const Eigen::VectorXd& guess);

  int dimension() const { return pre_->dimension(); }
  bool has_fault() const { return fault_ != nullptr; }
  // Throws Error for Stage::kFault when has_fault() is false.
  const System& stage(Stage stage) const;
  bool has_jump() const { return static_cast<bool>(jump_); }
  // The state just after switching; x itself without a jump map.
  Eigen::VectorXd jump(const Eigen::VectorXd& x, Stage from, Stage to) const;
  // The pre-fault operating point and the post-fault SEP.
  const Eigen::VectorXd& pre_fault_equilibrium() const { return pre_sep_; }
  const Eigen::VectorXd& post_fault_equilibrium() const { return post_sep_; }
  // The state at fault inception: the pre-fault equilibrium after the inception jump.
  Eigen::VectorXd fault_start() const;

 private:
  std::shared_ptr<const System> pre_, fault_, post_;
  JumpMap jump_;
  Eigen::VectorXd pre_sep_, post_sep_;
};

}  // namespace lyapkit
