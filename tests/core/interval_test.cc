// Interval arithmetic (interval.h), dual numbers (dual.h), interval
// polynomials in Bernstein form (interval_polynomial.h) and the positivity
// proofs of surd_positivity.h, against exact references: error-free
// transformations (two-sum, FMA) for the rounding of every operation,
// long-double sampling for inclusion, closed-form derivatives, and
// polynomials built from known roots.

#include "interval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "dual.h"
#include "interval_polynomial.h"
#include "surd_positivity.h"

namespace vsplan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// x + y = s + e exactly (Knuth's two-sum).
std::pair<double, double> TwoSum(double x, double y) {
  const double s = x + y;
  const double z = s - x;
  return {s, (x - (s - z)) + (y - z)};
}

// The exact real x_hi + x_lo lies in [lo, hi].
bool Encloses(const Interval& a, double x_hi, double x_lo) {
  const long double x = static_cast<long double>(x_hi) + static_cast<long double>(x_lo);
  return a.lo() <= x && x <= a.hi();
}

double RandomDouble(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-1060, 300);
  return std::ldexp(mantissa(rng), exponent(rng));
}

TEST(Interval, PointOperationsEncloseTheExactResultIncludingSubnormals) {
  std::mt19937_64 rng(1);
  for (int trial = 0; trial < 200000; ++trial) {
    const double x = RandomDouble(rng), y = RandomDouble(rng);
    const auto [s, s_error] = TwoSum(x, y);
    ASSERT_TRUE(Encloses(Interval(x) + Interval(y), s, s_error)) << x << " + " << y;
    const auto [d, d_error] = TwoSum(x, -y);
    ASSERT_TRUE(Encloses(Interval(x) - Interval(y), d, d_error)) << x << " - " << y;
    const double p = x * y;
    const double p_error = std::fma(x, y, -p);  // exact unless p underflows
    if (std::abs(p) > 0x1p-960) {
      ASSERT_TRUE(Encloses(Interval(x) * Interval(y), p, p_error)) << x << " * " << y;
    }
    if (y != 0.0 && std::abs(x / y) > 0x1p-960 && std::isfinite(x / y)) {
      const double q = x / y;
      const double q_error = -std::fma(q, y, -x) / y;  // x / y = q + r / y, r exact; its quotient rounds, far below
      const Interval quotient = Interval(x) / Interval(y);
      ASSERT_TRUE(quotient.lo() < q && q < quotient.hi()) << x << " / " << y;
      ASSERT_TRUE(Encloses(quotient, q, q_error)) << x << " / " << y;
    }
    const double r = std::sqrt(std::abs(x));
    const double r_error = -std::fma(r, r, -std::abs(x)) / (2.0 * r);  // first order: exact to ~u^2
    if (r > 0x1p-500) {
      ASSERT_TRUE(Encloses(Sqrt(Interval(std::abs(x))), r, r_error)) << "sqrt " << x;
    }
  }
  // Subnormal and zero results still widen outward.
  // 2^-1074 * 0.5 = 2^-1075 exactly, which rounds to 0 or 2^-1074.
  const Interval tiny = Interval(0x1p-1074) * Interval(0.5);
  EXPECT_LE(tiny.lo(), 0.0);
  EXPECT_GE(tiny.hi(), 0x1p-1074);
  EXPECT_LT((Interval(0.0) + Interval(0.0)).lo(), 0.0);
}

TEST(Interval, OperationsOnIntervalsContainEverySampledResult) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-3.0, 3.0), t(0.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    double a0 = u(rng), a1 = u(rng), b0 = u(rng), b1 = u(rng);
    if (a0 > a1) std::swap(a0, a1);
    if (b0 > b1) std::swap(b0, b1);
    const Interval a(a0, a1), b(b0, b1);
    for (int k = 0; k < 8; ++k) {
      const long double x = a0 + (a1 - a0) * static_cast<long double>(t(rng));
      const long double y = b0 + (b1 - b0) * static_cast<long double>(t(rng));
      const auto inside = [](const Interval& r, long double v) { return r.lo() <= v && v <= r.hi(); };
      ASSERT_TRUE(inside(a + b, x + y));
      ASSERT_TRUE(inside(a - b, x - y));
      ASSERT_TRUE(inside(a * b, x * y));
      ASSERT_TRUE(inside(Square(a), x * x));
      if (b0 > 0.0 || b1 < 0.0) {
        ASSERT_TRUE(inside(a / b, x / y));
      }
    }
  }
}

TEST(Interval, SquareIsTightDivisionByZeroIsUnboundedAndNaNNeverEscapes) {
  EXPECT_GE(Square(Interval(-1.0, 2.0)).lo(), 0.0);
  EXPECT_LE(Square(Interval(-1.0, 2.0)).hi(), 4.0 + 1e-12);
  EXPECT_EQ((Interval(1.0) / Interval(-1.0, 1.0)).lo(), -kInfinity);
  EXPECT_EQ((Interval(1.0) / Interval(0.0, 1.0)).hi(), kInfinity);
  const Interval unbounded = Interval::Entire() * Interval(0.0);  // 0 * inf products are skipped
  EXPECT_FALSE(std::isnan(unbounded.lo()) || std::isnan(unbounded.hi()));
  const Interval difference = Interval(kInfinity) - Interval(kInfinity);
  EXPECT_EQ(difference.lo(), -kInfinity);
  EXPECT_EQ(difference.hi(), kInfinity);
  EXPECT_EQ(Sqrt(Interval(-1e-300, 4.0)).lo(), 0.0);  // a sum of squares' rounding below 0
}

// g(w) = sqrt(1 + w^2) / (2 + w): value, first and second derivative in
// closed form, and their enclosures over an interval contain the sampled ones.
template <class T>
T TestFunction(const T& w) {
  return Sqrt(T(1.0) + Square(w)) / (T(2.0) + w);
}

TEST(Dual, DerivativesMatchTheClosedFormAndEncloseThemOverIntervals) {
  const auto exact = [](double w) {
    const double s = std::sqrt(1 + w * w), d = 2 + w;
    const double g = s / d;
    const double g1 = w / (s * d) - s / (d * d);
    const double g2 = 1 / (s * s * s * d) - 2 * w / (s * d * d) + 2 * s / (d * d * d);
    return std::array<double, 3>{g, g1, g2};
  };
  for (double w : {-0.7, 0.0, 0.3, 1.9}) {
    const Dual2<double> g = TestFunction(Dual2<double>::Variable(w));
    const std::array<double, 3> e = exact(w);
    EXPECT_NEAR(g.value, e[0], 1e-15);
    EXPECT_NEAR(g.first, e[1], 1e-14);
    EXPECT_NEAR(g.second, e[2], 1e-13);
    EXPECT_NEAR(TestFunction(Dual<double>::Variable(w)).derivative, e[1], 1e-14);
  }
  const Dual2<Interval> box = TestFunction(Dual2<Interval>::Variable(Interval(0.2, 0.45)));
  for (int i = 0; i <= 100; ++i) {
    const std::array<double, 3> e = exact(0.2 + 0.25 * i / 100);
    EXPECT_TRUE(box.value.Contains(e[0]));
    EXPECT_TRUE(box.first.Contains(e[1]));
    EXPECT_TRUE(box.second.Contains(e[2]));
  }
}

IntervalPolynomial FromRoots(const std::vector<double>& roots, double constant_added = 0.0) {
  return IntervalPolynomial::Exact(Polynomial::FromRoots(roots) + Polynomial({constant_added}));
}

TEST(BernsteinForm, HullEnclosesThePolynomialOnEverySubinterval) {
  const IntervalPolynomial p = FromRoots({0.1, 0.35, 0.8, 1.4});
  std::vector<Interval> b = BernsteinCoefficients(p), left, right;
  const Polynomial exact = Polynomial::FromRoots({0.1, 0.35, 0.8, 1.4});
  double lo = 0.0, hi = 1.0;
  for (int depth = 0; depth < 12; ++depth) {
    const Interval hull = BernsteinHull(b);
    for (int i = 0; i <= 50; ++i) EXPECT_TRUE(hull.Contains(exact.Evaluate(lo + (hi - lo) * i / 50.0)));
    EXPECT_TRUE(b.front().Contains(exact.Evaluate(lo)));  // end coefficients are end values
    EXPECT_TRUE(b.back().Contains(exact.Evaluate(hi)));
    SplitBernstein(b, &left, &right);
    if (depth % 2 == 0) {
      b = left, hi = 0.5 * (lo + hi);
    } else {
      b = right, lo = 0.5 * (lo + hi);
    }
  }
}

SurdPolynomial PolynomialOnly(const IntervalPolynomial& a) {
  return {a, IntervalPolynomial(), IntervalPolynomial(), false};
}

TEST(SurdPositivity, ProvesATouchingSquareAndRefutesOneBelowZero) {
  // (w - 0.3)^2 (w - 0.7)^2 + 1e-9: minimum 1e-9 at two points.
  EXPECT_EQ(ProveNonnegativeOnUnitInterval(PolynomialOnly(FromRoots({0.3, 0.3, 0.7, 0.7}, 1e-9))).outcome,
            PositivityProof::Outcome::kProven);
  const PositivityProof below = ProveNonnegativeOnUnitInterval(PolynomialOnly(FromRoots({0.3, 0.3, 0.7, 0.7}, -1e-9)));
  ASSERT_EQ(below.outcome, PositivityProof::Outcome::kRefuted);
  EXPECT_LT(Polynomial::FromRoots({0.3, 0.3, 0.7, 0.7}).Evaluate(below.refuted_at), 1e-9);
  // An exact double root is >= 0 but not > 0.
  EXPECT_NE(ProveNonnegativeOnUnitInterval(PolynomialOnly(FromRoots({0.5, 0.5})), /*strict=*/true).outcome,
            PositivityProof::Outcome::kProven);
}

// The configuration that defeated squared candidate polynomials: A = k c Q and
// B = Q with a common factor Q that changes sign, so A^2 - B^2 S = Q^2 (...)
// has only double roots. f = Q (k c + sqrt(S)) changes sign with Q.
TEST(SurdPositivity, ACommonFactorOfBothTermsCannotHideANegativeValue) {
  const IntervalPolynomial Q = FromRoots({0.4});  // w - 0.4
  const IntervalPolynomial c = IntervalPolynomial::Exact(Polynomial({1.0, 0.5}));
  const IntervalPolynomial S = IntervalPolynomial::Exact(Polynomial({2.0, 0.0, 1.0}));  // 2 + w^2
  const SurdPolynomial f{Interval(0.8) * c * Q, Q, S, true};
  const PositivityProof proof = ProveNonnegativeOnUnitInterval(f);
  ASSERT_EQ(proof.outcome, PositivityProof::Outcome::kRefuted);
  EXPECT_LT(proof.refuted_at, 0.4);
  // Shifted up so that it stays positive, it is proven.
  const SurdPolynomial g{Interval(0.8) * c * Q + IntervalPolynomial::Constant(Interval(1.5)), Q, S, true};
  EXPECT_EQ(ProveNonnegativeOnUnitInterval(g).outcome, PositivityProof::Outcome::kProven);
}

// A + B sqrt(S) with A and B of opposite signs and a near-touching minimum:
// 2 - w (1 + sqrt(3 - w^2... )) like the image atom of the unified lens.
TEST(SurdPositivity, MixedSignsAreDecidedByTheSquaredTermWithTheSignsKnown) {
  // f = (1 + 1e-8) sqrt(1 + w^2) - (1 + w^2)^... : with A = -(w^2 + 1) (< 0)
  // and B = 1 + eps (> 0), S = 1 + w^2: f = (1 + eps) rho - rho^2 = rho (1 + eps - rho),
  // >= 0 exactly where rho <= 1 + eps, i.e. w^2 <= 2 eps + eps^2.
  const IntervalPolynomial S = IntervalPolynomial::Exact(Polynomial({1.0, 0.0, 1.0}));
  const SurdPolynomial tight{Interval(-1.0) * S, IntervalPolynomial::Constant(Interval(1.0 + 1e-8)), S, true};
  const PositivityProof proof = ProveNonnegativeOnUnitInterval(tight);
  ASSERT_EQ(proof.outcome, PositivityProof::Outcome::kRefuted);
  EXPECT_GT(proof.refuted_at, std::sqrt(2e-8));
  // With B = 2 on [0, 1]: f = rho (2 - rho) >= rho (2 - sqrt 2) > 0.
  const SurdPolynomial loose{Interval(-1.0) * S, IntervalPolynomial::Constant(Interval(2.0)), S, true};
  EXPECT_EQ(ProveNonnegativeOnUnitInterval(loose, /*strict=*/true).outcome, PositivityProof::Outcome::kProven);
}

}  // namespace
}  // namespace vsplan
