// An independent replay of a certificate (issue 11, item 4): every leaf of the proof of the
// Zubov M = 16 region is re-evaluated in MPFI interval arithmetic (not Arb), with this file's
// own derivative tables and Horner loops: the boundary segments and discarded boxes have V > c,
// the proved boxes V̇ < 0 (true dynamics, MPFI sin/cos), the local boxes lie in N, and the
// leaves tile B. The same for a model file's certificate (models/smib.toml), whose V̇ enclosure
// also uses the split form V̇ = ∇V·(A x) + ∇V·(f − A x) (solvers/certify/certify_tapes.cpp).
#include <gtest/gtest.h>
#include <mpfi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "lib/gfl/gfl_system.h"
#include "lib/gfl/model.h"
#include "lib/poly/two_variable_internal.h"
#include "solvers/certify/certify.h"
#include "solvers/methods/certify_method.h"
#include "symbolic/model/model_file.h"

namespace lyapkit {
namespace {

constexpr mp_prec_t kPrecision = 80;  // bits; other than Arb's 64 on purpose

class Interval {
 public:
  Interval() { mpfi_init2(v_, kPrecision); }
  explicit Interval(double x) : Interval() { mpfi_set_d(v_, x); }
  Interval(double lo, double hi) : Interval() { mpfi_interv_d(v_, lo, hi); }
  Interval(const Interval& o) : Interval() { mpfi_set(v_, o.v_); }
  Interval& operator=(const Interval& o) {
    mpfi_set(v_, o.v_);
    return *this;
  }
  ~Interval() { mpfi_clear(v_); }
  mpfi_ptr get() { return v_; }
  mpfi_srcptr get() const { return v_; }
  double lower() const { return end(true); }
  double upper() const { return end(false); }
  friend Interval operator+(const Interval& a, const Interval& b) {
    Interval r;
    mpfi_add(r.v_, a.v_, b.v_);
    return r;
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    Interval r;
    mpfi_sub(r.v_, a.v_, b.v_);
    return r;
  }
  friend Interval operator*(const Interval& a, const Interval& b) {
    Interval r;
    mpfi_mul(r.v_, a.v_, b.v_);
    return r;
  }

 private:
  // The left or right end, rounded outward to a double.
  double end(bool left) const {
    mpfr_t x;
    mpfr_init2(x, kPrecision);
    if (left) {
      mpfi_get_left(x, v_);
    } else {
      mpfi_get_right(x, v_);
    }
    const double d = mpfr_get_d(x, left ? MPFR_RNDD : MPFR_RNDU);
    mpfr_clear(x);
    return d;
  }

  mpfi_t v_;
};

// The coefficients b_ij of V(m + h) = Σ b_ij h1^i h2^j, from the binomial expansion
// b_ij = Σ_{k ≥ i, l ≥ j} C(k, i) C(l, j) c_kl m1^(k−i) m2^(l−j) (not the prover's synthetic
// division).
std::vector<Interval> shifted(const Polynomial2& V, const Interval& m1, const Interval& m2) {
  const int M = V.degree(), n = M + 1;
  std::vector<Interval> p1(static_cast<size_t>(n), Interval(1.0)), p2 = p1;
  for (int k = 1; k <= M; ++k) {
    p1[static_cast<size_t>(k)] = p1[static_cast<size_t>(k - 1)] * m1;
    p2[static_cast<size_t>(k)] = p2[static_cast<size_t>(k - 1)] * m2;
  }
  auto binomial = [](int a, int b) {
    long r = 1;
    for (int t = 1; t <= b; ++t) r = r * (a - b + t) / t;
    return r;
  };
  std::vector<Interval> b(static_cast<size_t>(n * n), Interval(0.0));
  for (int k = 0; k <= M; ++k)
    for (int l = 0; k + l <= M; ++l) {
      if (V.at(k, l) == 0) continue;
      const Interval ckl(V.at(k, l));
      for (int i = 0; i <= k; ++i)
        for (int j = 0; j <= l; ++j) {
          Interval t = ckl * p1[static_cast<size_t>(k - i)] * p2[static_cast<size_t>(l - j)];
          mpfi_mul_si(t.get(), t.get(), binomial(k, i) * binomial(l, j));
          b[static_cast<size_t>(i * n + j)] = b[static_cast<size_t>(i * n + j)] + t;
        }
    }
  return b;
}

// ∂^a1 ∂^a2 of the polynomial with coefficients b (degree M), as interval coefficients.
struct Table {
  int degree;
  std::vector<Interval> c;  // c[i * (degree + 1) + j]
  Table(const std::vector<Interval>& b, int M, int a1, int a2) : degree(M) {
    const int n = degree + 1;
    c.assign(static_cast<size_t>(n * n), Interval(0.0));
    for (int i = a1; i <= degree; ++i)
      for (int j = a2; i + j <= degree; ++j) {
        long factor = 1;
        for (int k = 0; k < a1; ++k) factor *= i - k;
        for (int k = 0; k < a2; ++k) factor *= j - k;
        Interval& t = c[static_cast<size_t>((i - a1) * n + (j - a2))];
        mpfi_mul_si(t.get(), b[static_cast<size_t>(i * n + j)].get(), factor);
      }
  }
  Interval operator()(const Interval& x1, const Interval& x2) const {
    const int n = degree + 1;
    Interval acc(0.0);
    for (int i = degree; i >= 0; --i) {
      Interval inner(0.0);
      for (int j = degree - i; j >= 0; --j) inner = inner * x2 + c[static_cast<size_t>(i * n + j)];
      acc = acc * x1 + inner;
    }
    return acc;
  }
};

// The coefficients in h of p = ∇V·(A x), x = c + h, from V's coefficients b in h:
// Σ_i ∂_iV(h)·((A c)_i + A_i1 h1 + A_i2 h2), multiplied out here (the prover forms p in x and
// shifts it).
std::vector<Interval> along_linear(const std::vector<Interval>& b, int M,
                                   const std::array<double, 4>& A, const Interval& c1,
                                   const Interval& c2) {
  const int n = M + 1;
  std::vector<Interval> p(static_cast<size_t>(n * n), Interval(0.0));
  for (int row = 0; row < 2; ++row) {
    const Table d(b, M, row == 0 ? 1 : 0, row == 1 ? 1 : 0);
    const Interval a1(A[static_cast<size_t>(2 * row)]), a2(A[static_cast<size_t>(2 * row + 1)]);
    const Interval ac = a1 * c1 + a2 * c2;
    for (int i = 0; i < M; ++i)
      for (int j = 0; i + j < M; ++j) {
        const Interval& t = d.c[static_cast<size_t>(i * n + j)];
        Interval& p0 = p[static_cast<size_t>(i * n + j)];
        Interval& p1 = p[static_cast<size_t>((i + 1) * n + j)];
        Interval& p2 = p[static_cast<size_t>(i * n + j + 1)];
        p0 = p0 + t * ac;
        p1 = p1 + t * a1;
        p2 = p2 + t * a2;
      }
  }
  return p;
}

// V, V1, V2, V11, V12, V22 in h = x − (centre of the grid cell holding x), per cell; with a
// matrix A also p = ∇V·(A x), p1, p2.
class CellTables {
 public:
  struct Tables {
    std::vector<Table> t, p;
    Interval c1, c2;
  };
  CellTables(const Polynomial2& V, std::array<double, 2> min, std::array<double, 2> h,
             std::optional<std::array<double, 4>> A = std::nullopt)
      : V_(V), min_(min), h_(h), A_(A) {}
  const Tables& operator()(double x1, double x2) {
    const int i = static_cast<int>(std::floor((x1 - min_[0]) / h_[0]));
    const int j = static_cast<int>(std::floor((x2 - min_[1]) / h_[1]));
    auto it = cells_.find({i, j});
    if (it != cells_.end()) return it->second;
    const Interval c1(min_[0] + (i + 0.5) * h_[0]), c2(min_[1] + (j + 0.5) * h_[1]);
    const std::vector<Interval> b = shifted(V_, c1, c2);
    const int M = V_.degree();
    Tables t{{Table(b, M, 0, 0), Table(b, M, 1, 0), Table(b, M, 0, 1), Table(b, M, 2, 0),
              Table(b, M, 1, 1), Table(b, M, 0, 2)},
             {},
             c1,
             c2};
    if (A_) {
      const std::vector<Interval> pb = along_linear(b, M, *A_, c1, c2);
      t.p = {Table(pb, M, 0, 0), Table(pb, M, 1, 0), Table(pb, M, 0, 1)};
    }
    return cells_.emplace(std::make_pair(i, j), std::move(t)).first->second;
  }

 private:
  const Polynomial2& V_;
  std::array<double, 2> min_, h_;
  std::optional<std::array<double, 4>> A_;
  std::map<std::pair<int, int>, Tables> cells_;
};

// One leaf (midpoint m, half-widths r) in the intervals of the centred forms: M the midpoint,
// X the box, H = X − M, and h = M − c, Y = X − c from the centre c of the leaf's grid cell,
// whose tables are T.
struct LeafForms {
  LeafForms(CellTables& by_cell, double m1, double m2, double r1, double r2)
      : m{m1, m2},
        r{r1, r2},
        M1(m1),
        M2(m2),
        X1(m1 - r1, m1 + r1),
        X2(m2 - r2, m2 + r2),
        H1(-r1, r1),
        H2(-r2, r2),
        T(by_cell(m1, m2)),
        h1(M1 - T.c1),
        h2(M2 - T.c2),
        Y1(X1 - T.c1),
        Y2(X2 - T.c2) {}
  const double m[2], r[2];
  const Interval M1, M2, X1, X2, H1, H2;
  const CellTables::Tables& T;
  const Interval h1, h2, Y1, Y2;

  // V on the box: V(h) + ∇V(Y)·H.
  Interval value() const { return T.t[0](h1, h2) + T.t[1](Y1, Y2) * H1 + T.t[2](Y1, Y2) * H2; }
  // V̇ on the box for f = (x2, f2): V̇(M) + ∇V̇(X)·H, from f2 at the midpoint (f2m) and on the box
  // (f2x) and ∂f2/∂x1, ∂f2/∂x2 on the box.
  Interval vdot(const Interval& f2m, const Interval& f2x, const Interval& d1f2,
                const Interval& d2f2) const {
    const Table &V1 = T.t[1], &V2 = T.t[2], &V11 = T.t[3], &V12 = T.t[4], &V22 = T.t[5];
    const Interval g1 = V1(Y1, Y2), g2 = V2(Y1, Y2), h12 = V12(Y1, Y2);
    const Interval vdot_mid = V1(h1, h2) * M2 + V2(h1, h2) * f2m;
    const Interval d1 = V11(Y1, Y2) * X2 + h12 * f2x + g2 * d1f2;
    const Interval d2 = h12 * X2 + g1 + V22(Y1, Y2) * f2x + g2 * d2f2;
    return vdot_mid + d1 * H1 + d2 * H2;
  }
};

// The check of a leaf that is not proved: a boundary or discarded leaf lies above the level c
// (V > c on the box); a local one within the local certificate's N = [−n1, n1] × [−n2, n2].
void expect_unproved_leaf(const LeafForms& L, CertifyLeaf::Kind kind, double c, double n1,
                          double n2) {
  const double m1 = L.m[0], m2 = L.m[1], r1 = L.r[0], r2 = L.r[1];
  if (kind == CertifyLeaf::kLocal) {
    EXPECT_LE(std::abs(m1) + r1, n1);
    EXPECT_LE(std::abs(m2) + r2, n2);
  } else {
    const Interval v = L.value();
    EXPECT_GT(v.lower(), c) << m1 << ", " << m2;
  }
}

TEST(CertifyReplay, MpfiConfirmsEveryLeafOfTheZubovCertificate) {
  const GflModel model{Params{}};
  ZubovLyapunovOptions z;
  CertifyOptions o;
  o.search = false;
  o.estimate_cct = false;
  o.record_leaves = true;
  const CertifiedCandidate cand = certify_zubov(gfl_scenario(model), z, o);
  const CertifyResult& r = cand.result;
  ASSERT_TRUE(r.certified) << r.proof.message;
  const CertifyProof& p = r.proof;
  ASSERT_FALSE(p.leaves.empty());
  const double c = p.level;

  // Each leaf lies in one cell of B's grid (or of a cell next to B); the prover expands V about
  // that cell's centre, and so does the replay.
  const CellGrid& g = p.cells;
  const Polynomial2 V = dense2(cand.V, "replay");
  CellTables by_cell(V, {g.min[0], g.min[1]}, {g.h[0], g.h[1]});
  // f2 = P_e (sin α − sin(x1 + α)) − D cos(x1 + α) x2, the dynamics the proof certifies.
  const StageModel& post = model.stage(Stage::kPostFault);
  const Interval Pe(post.Pe), D(post.D),
      alpha = Interval(model.sep_delta()) - Interval(post.theta1);
  Interval sin_alpha;
  mpfi_sin(sin_alpha.get(), alpha.get());
  auto trig = [&](const Interval& x1, Interval& s, Interval& co) {
    const Interval a = x1 + alpha;
    mpfi_sin(s.get(), a.get());
    mpfi_cos(co.get(), a.get());
  };

  double area = 0;
  long replayed = 0;
  const std::array<double, 4> b = {g.min[0], g.min[0] + g.n[0] * g.h[0], g.min[1],
                                   g.min[1] + g.n[1] * g.h[1]};
  for (const CertifyLeaf& leaf : p.leaves) {
    const double m1 = leaf.mid[0], m2 = leaf.mid[1], r1 = leaf.rad[0], r2 = leaf.rad[1];
    ASSERT_GE(m1 - r1, b[0]);
    ASSERT_LE(m1 + r1, b[1]);
    ASSERT_GE(m2 - r2, b[2]);
    ASSERT_LE(m2 + r2, b[3]);
    const LeafForms L(by_cell, m1, m2, r1, r2);
    if (leaf.kind != CertifyLeaf::kProved) {
      expect_unproved_leaf(L, leaf.kind, c, r.local.n[0], r.local.n[1]);
    } else {
      Interval sm, cm, sx, cx;
      trig(L.M1, sm, cm);
      trig(L.X1, sx, cx);
      const Interval f2m = Pe * (sin_alpha - sm) - D * cm * L.M2;
      const Interval f2x = Pe * (sin_alpha - sx) - D * cx * L.X2;
      const Interval d1f2 = D * sx * L.X2 - Pe * cx, d2f2 = Interval(0.0) - D * cx;
      const Interval vdot = L.vdot(f2m, f2x, d1f2, d2f2);
      EXPECT_LT(vdot.upper(), 0) << m1 << ", " << m2;
    }
    const double x[2] = {m1, m2};
    if (leaf.kind != CertifyLeaf::kBoundary) {
      area += 4 * r1 * r2;
      EXPECT_TRUE(g.contains(x));
    } else {
      EXPECT_FALSE(g.contains(x));
    }
    ++replayed;
  }
  // The 2-D leaves tile B: dyadic boxes of B's cells that do not overlap (a DFS of halvings),
  // so their areas add up to B's.
  const double b_area = static_cast<double>(g.count()) * g.h[0] * g.h[1];
  EXPECT_NEAR(area, b_area, 1e-12 * b_area);
  EXPECT_EQ(replayed, static_cast<long>(p.leaves.size()));
  EXPECT_EQ(p.proved + p.discarded + p.local,
            static_cast<long>(p.leaves.size()) -
                std::count_if(p.leaves.begin(), p.leaves.end(), [](const CertifyLeaf& l) {
                  return l.kind == CertifyLeaf::kBoundary;
                }));
}

// The same replay for a model file's certificate (solvers/certify/certify.h), models/smib.toml:
// its dynamics written out here from the file's parameters (not the model's compiled tape), f =
// F(SEP + x) − F(SEP) with F = (ω, (P_m − P_max sin δ − D ω)/M).
TEST(CertifyReplay, MpfiConfirmsEveryLeafOfTheSmibModelFileCertificate) {
  const ModelFile model = ModelFile::load(std::string(LYAPKIT_SOURCE_DIR) + "/models/smib.toml");
  CertifyOptions o;
  o.search = false;
  o.estimate_cct = false;
  o.record_leaves = true;
  const CertifiedCandidate cand =
      certify_zubov(model.scenario(), ZubovLyapunovOptions{}, o, model.name());
  const CertifyResult& r = cand.result;
  ASSERT_TRUE(r.certified) << r.proof.message;
  const CertifyProof& p = r.proof;
  ASSERT_FALSE(p.leaves.empty());
  const double c = p.level;
  const Polynomial2 V = dense2(cand.V, "replay");
  const CellGrid& g = p.cells;
  const System& post = model.stage(Stage::kPostFault);
  const Eigen::VectorXd& sep = model.scenario().post_fault_equilibrium();
  const Interval Pm(post.value_of("Pm")), Pmax(post.value_of("Pmax")), D(post.value_of("D")),
      Mi(post.value_of("M")), ds(sep[0]), ws(sep[1]);
  auto f2 = [&](const Interval& x1, const Interval& x2) {
    Interval s;
    mpfi_sin(s.get(), (ds + x1).get());
    Interval v = Pm - Pmax * s - D * (ws + x2);
    mpfi_div(v.get(), v.get(), Mi.get());
    return v;
  };
  const Interval f2_sep = f2(Interval(0.0), Interval(0.0));
  auto d1f2 = [&](const Interval& x1) {  // ∂f2/∂x1 = −P_max cos(δ_s + x1)/M
    Interval co;
    mpfi_cos(co.get(), (ds + x1).get());
    Interval v = Interval(0.0) - Pmax * co;
    mpfi_div(v.get(), v.get(), Mi.get());
    return v;
  };
  Interval d2f2 = Interval(0.0) - D;  // −D/M
  mpfi_div(d2f2.get(), d2f2.get(), Mi.get());
  // The split V̇ = ∇V·(A x) + ∇V·g, g = f − A x, with A ≈ ∂f(0) (this test's own doubles).
  auto mid = [](const Interval& v) { return 0.5 * (v.lower() + v.upper()); };
  const std::array<double, 4> A = {0.0, 1.0, mid(d1f2(Interval(0.0))), mid(d2f2)};
  CellTables by_cell(V, {g.min[0], g.min[1]}, {g.h[0], g.h[1]}, A);

  double area = 0;
  long split_only = 0;  // proved leaves whose centred form alone reaches 0
  for (const CertifyLeaf& leaf : p.leaves) {
    const double m1 = leaf.mid[0], m2 = leaf.mid[1], r1 = leaf.rad[0], r2 = leaf.rad[1];
    const LeafForms L(by_cell, m1, m2, r1, r2);
    const Interval &M1 = L.M1, &M2 = L.M2, &X1 = L.X1, &X2 = L.X2, &H1 = L.H1, &H2 = L.H2;
    const Interval &h1 = L.h1, &h2 = L.h2, &Y1 = L.Y1, &Y2 = L.Y2;
    const CellTables::Tables& T = L.T;
    if (leaf.kind != CertifyLeaf::kProved) {
      expect_unproved_leaf(L, leaf.kind, c, r.local.n[0], r.local.n[1]);
    } else {
      const Interval f2m = f2(M1, M2) - f2_sep, f2x = f2(X1, X2) - f2_sep;
      Interval vdot = L.vdot(f2m, f2x, d1f2(X1), d2f2);
      const Table &V2 = T.t[2], &V12 = T.t[4], &V22 = T.t[5];
      const Interval g2 = V2(Y1, Y2), h12 = V12(Y1, Y2);
      // The split form: p by its centred form; q = ∇V·g by the mean-value form with
      // g(X) ⊂ g(m) + (J(X) − A)·H (g1 = 0: f1 = x2 is linear).
      const Interval a21(A[2]), a22(A[3]);
      const Interval g2m = f2m - a21 * M1 - a22 * M2, j21 = d1f2(X1) - a21, j22 = d2f2 - a22;
      const Interval g2x = g2m + j21 * H1 + j22 * H2;
      const Interval q =
          V2(h1, h2) * g2m + (h12 * g2x + g2 * j21) * H1 + (V22(Y1, Y2) * g2x + g2 * j22) * H2;
      const Interval split = T.p[0](h1, h2) + T.p[1](Y1, Y2) * H1 + T.p[2](Y1, Y2) * H2 + q;
      if (!(vdot.upper() < 0)) ++split_only;
      mpfi_intersect(vdot.get(), vdot.get(), split.get());
      EXPECT_LT(vdot.upper(), 0) << m1 << ", " << m2;
    }
    const double x[2] = {m1, m2};
    if (leaf.kind != CertifyLeaf::kBoundary) {
      area += 4 * r1 * r2;
      EXPECT_TRUE(g.contains(x));
    } else {
      EXPECT_FALSE(g.contains(x));
    }
  }
  EXPECT_GT(split_only, 0);  // the split form proves boxes the centred form cannot
  const double b_area = static_cast<double>(g.count()) * g.h[0] * g.h[1];
  EXPECT_NEAR(area, b_area, 1e-12 * b_area);
  EXPECT_EQ(p.proved + p.discarded + p.local,
            std::count_if(p.leaves.begin(), p.leaves.end(),
                          [](const CertifyLeaf& l) { return l.kind != CertifyLeaf::kBoundary; }));
}

}  // namespace
}  // namespace lyapkit
