// Polynomial arithmetic against exact expansions and long double / binary128
// evaluation; the certified minimum and roots on [0, 1] against closed forms
// built from known roots (Ceres polynomial_test style) and dense sampling.

#include "vsplan/core/path/polynomial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "interval_minimum.h"

namespace vsplan {
namespace {

constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2.0;
// long double on x86-64 has a 64-bit significand: its rounding is 2^-11 of
// double's, so a double error bound scaled by this covers a long double
// reference computed the same way.
constexpr long double kLongDoubleRelativeRoundoff = 0x1p-11L;
// A simple (quadratic) minimum or root is located to the point where the
// derivative, resp. p, drops below its rounding: ~1e-15 / curvature.
constexpr double kSimpleArgminTolerance = 1e-12;
// Property tests: dense sampling (the brief's acceptance criterion).
constexpr int kRandomPolynomialCount = 500;
constexpr int kSamplePoints = 10000;
constexpr double kSamplingRelativeTolerance = 1e-9;
// The closure slack kMinimumValueTolerance (2.5e-13) plus the long double
// reference's rounding: 1e-12 relative to 1 + |value|, the brief's "1e-12-ish".
constexpr double kBeatsSamplingTolerance = 1e-12;
// The random polynomials below need at most ~50 boxes (measured 47 over
// 14 500); twenty times that flags a regression of the branch and bound.
constexpr int kBoxBudget = 1000;

// GCC's binary128 (113-bit significand), for references that must be far more
// accurate than double-double.
using Quad = __float128;
Quad QuadAbs(Quad x) { return x < 0 ? -x : x; }

Quad EvaluateQuad(const Polynomial& p, double w) {
  Quad y = p.coefficients().back();
  for (int k = p.Degree() - 1; k >= 0; --k) y = y * static_cast<Quad>(w) + static_cast<Quad>(p.Coefficient(k));
  return y;
}

long double EvaluateLongDouble(const Polynomial& p, long double w) {
  long double y = p.coefficients().back();
  for (int k = p.Degree() - 1; k >= 0; --k) y = y * w + p.Coefficient(k);
  return y;
}

// The rounding bound of EvaluateLongDouble, from the double one.
long double LongDoubleErrorBound(const Polynomial& p, double w) {
  return kLongDoubleRelativeRoundoff * p.EvaluationErrorBound(w);
}

// sum_k |a_k| |w|^k.
double AbsoluteValueSum(const Polynomial& p, double w) {
  std::vector<double> magnitudes;
  for (const double a : p.coefficients()) magnitudes.push_back(std::abs(a));
  return Polynomial(magnitudes).Evaluate(std::abs(w));
}

double SumOfAbsCoefficients(const Polynomial& p) { return AbsoluteValueSum(p, 1.0); }

// The shifted Chebyshev polynomial T_n(2w - 1) by the three-term recurrence;
// integer coefficients, exact in double while below 2^53 (n <= 22).
Polynomial ShiftedChebyshev(int n) {
  const Polynomial x({-1.0, 2.0});
  Polynomial previous({1.0});
  Polynomial current = x;
  if (n == 0) return previous;
  for (int k = 1; k < n; ++k) {
    Polynomial next = 2.0 * x * current - previous;
    previous = current;
    current = next;
  }
  return current;
}

Polynomial RandomPolynomial(int degree, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  std::vector<double> a(static_cast<size_t>(degree) + 1);
  for (double& c : a) c = coefficient(rng);
  return Polynomial(a);
}

// A product of quadratics (w - r1)(w - r2) + s (times one linear factor for
// odd degrees): roots and near-double roots inside and around [0, 1].
Polynomial RandomProductOfQuadratics(int degree, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> root(-0.25, 1.25);
  std::uniform_real_distribution<double> shift(-0.02, 0.02);
  Polynomial p({degree % 2 == 1 ? -root(rng) : 1.0, degree % 2 == 1 ? 1.0 : 0.0});
  for (int k = 0; k < degree / 2; ++k) p *= Polynomial::FromRoots({root(rng), root(rng)}) + Polynomial({shift(rng)});
  return p;
}

// The minimum of p over kSamplePoints + 1 equally spaced points of [0, 1].
struct SampledMinimum {
  double value = std::numeric_limits<double>::infinity();  // Horner in double, as a caller would sample
  double w = 0.0;
  // min_i (p(w_i) -+ bound) in long double: below, resp. above, min_i p(w_i).
  long double lower = std::numeric_limits<long double>::infinity();
  long double upper = std::numeric_limits<long double>::infinity();
};

SampledMinimum SampleMinimum(const Polynomial& p) {
  SampledMinimum sampled;
  for (int i = 0; i <= kSamplePoints; ++i) {
    const double w = static_cast<double>(i) / kSamplePoints;
    const double value = p.Evaluate(w);
    if (value < sampled.value) {
      sampled.value = value;
      sampled.w = w;
    }
    const long double reference = EvaluateLongDouble(p, w);
    sampled.lower = std::min(sampled.lower, reference - LongDoubleErrorBound(p, w));
    sampled.upper = std::min(sampled.upper, reference + LongDoubleErrorBound(p, w));
  }
  return sampled;
}

double GapTarget(const Polynomial& p) { return kMinimumGapTolerance * (1.0 + p.MaxAbsCoefficient()); }

// The invariants of every result, against a closed-form minimum `expected`
// which the exact minimum of p's double coefficients lies within
// `uncertainty` of (0 when the coefficients are exact).
void ExpectCertifiedMinimum(const Polynomial& p, const IntervalMinimum& m, double expected, double uncertainty,
                            double value_tolerance) {
  EXPECT_LE(m.lower_bound, expected + uncertainty);
  EXPECT_GE(m.upper_bound, expected - uncertainty);
  EXPECT_NEAR(m.value, expected, value_tolerance);
  EXPECT_LE(m.lower_bound, m.value);
  EXPECT_LE(m.value, m.upper_bound);
  EXPECT_LE(m.value - m.lower_bound, GapTarget(p));
  EXPECT_GE(m.w, 0.0);
  EXPECT_LE(m.w, 1.0);
  EXPECT_EQ(m.value, p.EvaluateAccurately(m.w).value);
}

// The value at a simple minimum: compensated evaluation (~u |value|) at an
// argmin located to ~1e-15, a few ulps.
double ValueTolerance(double expected) { return 4 * kUnitRoundoff * (1.0 + std::abs(expected)); }

// How far the coefficients of FromRoots(roots) can be from the exact product:
// each factor rounds each coefficient twice, relative to the coefficients of
// prod (w + |r|), whose sum is prod (1 + |r|).
double FromRootsRounding(const std::vector<double>& roots) {
  double magnitude = 1.0;
  for (const double r : roots) magnitude *= 1.0 + std::abs(r);
  return RoundingGamma(2 * static_cast<int>(roots.size())) * magnitude;
}

double DistanceToNearest(double w, const std::vector<double>& points) {
  double distance = std::numeric_limits<double>::infinity();
  for (const double x : points) distance = std::min(distance, std::abs(w - x));
  return distance;
}

// --- Polynomial -------------------------------------------------------------

TEST(PolynomialTest, CoefficientsAreLowestDegreeFirst) {
  const Polynomial p({1.0, 2.0, 3.0});
  EXPECT_EQ(p.Degree(), 2);
  EXPECT_EQ(p.Evaluate(2.0), 17.0);  // 1 + 2 * 2 + 3 * 4
  EXPECT_EQ(p.Coefficient(0), 1.0);
  EXPECT_EQ(p.Coefficient(2), 3.0);
  EXPECT_EQ(p.Coefficient(3), 0.0);
  EXPECT_EQ(p.MaxAbsCoefficient(), 3.0);
}

TEST(PolynomialTest, TrimsOnlyExactTrailingZeros) {
  EXPECT_EQ(Polynomial({1.0, 0.0, 0.0}).Degree(), 0);
  EXPECT_EQ(Polynomial({0.0, std::numeric_limits<double>::denorm_min()}).Degree(), 1);
  EXPECT_EQ(Polynomial({1.0, 2.0, -0.0}).Degree(), 1);
  EXPECT_TRUE(Polynomial().IsZero());
  EXPECT_TRUE(Polynomial({0.0, 0.0}).IsZero());
  EXPECT_TRUE(Polynomial(std::vector<double>{}).IsZero());
  EXPECT_EQ(Polynomial().Degree(), 0);
  const Polynomial p({1.0, -2.0, 4.0});
  EXPECT_TRUE((p - p).IsZero());
  EXPECT_FALSE(Polynomial({1.0, std::numeric_limits<double>::quiet_NaN()}).IsFinite());
}

TEST(PolynomialTest, FromRootsMatchesTheExpandedProduct) {
  // 2 (w - 1)(w - 2)(w - 3) = 2 w^3 - 12 w^2 + 22 w - 12.
  const Polynomial p = Polynomial::FromRoots({1.0, 2.0, 3.0}, 2.0);
  EXPECT_EQ(p.coefficients(), (std::vector<double>{-12.0, 22.0, -12.0, 2.0}));
  EXPECT_EQ(Polynomial::FromRoots({}, -3.0).coefficients(), std::vector<double>{-3.0});
  for (const double root : {1.0, 2.0, 3.0}) EXPECT_EQ(p.Evaluate(root), 0.0);
}

TEST(PolynomialTest, FromRootsVanishesAtInexactRootsWithinTheErrorBound) {
  const std::vector<double> roots = {0.1, 0.3, 0.35, 0.7, 0.9};
  const Polynomial p = Polynomial::FromRoots(roots, 3.0);
  for (const double root : roots) {
    // The coefficients round while multiplying out: a few ulps of sum |a_k| w^k.
    EXPECT_LE(std::abs(p.Evaluate(root)), 8 * kUnitRoundoff * roots.size() * AbsoluteValueSum(p, root));
  }
}

TEST(PolynomialTest, DerivativeOfKnownPolynomials) {
  EXPECT_EQ(Polynomial({5.0, 3.0, -2.0, 4.0}).Derivative().coefficients(), (std::vector<double>{3.0, -4.0, 12.0}));
  EXPECT_TRUE(Polynomial({7.0}).Derivative().IsZero());
  // d/dw (w - 0.5)^3 = 3 (w - 0.5)^2, at roots and elsewhere.
  const Polynomial cube = Polynomial::FromRoots({0.5, 0.5, 0.5});
  const Polynomial expected = Polynomial::FromRoots({0.5, 0.5}, 3.0);
  EXPECT_EQ(cube.Derivative().coefficients(), expected.coefficients());
}

TEST(PolynomialTest, ArithmeticIsExactOnSmallIntegers) {
  const Polynomial w_plus_1({1.0, 1.0});
  const Polynomial w_minus_1({-1.0, 1.0});
  EXPECT_EQ((w_plus_1 * w_minus_1).coefficients(), (std::vector<double>{-1.0, 0.0, 1.0}));
  EXPECT_EQ((w_plus_1 + w_minus_1).coefficients(), (std::vector<double>{0.0, 2.0}));
  EXPECT_EQ((w_plus_1 - w_minus_1).coefficients(), std::vector<double>{2.0});
  EXPECT_EQ((-w_plus_1).coefficients(), (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ((0.5 * w_plus_1).coefficients(), (std::vector<double>{0.5, 0.5}));
  EXPECT_EQ((w_plus_1 * 0.0).Degree(), 0);
  Polynomial accumulated = w_plus_1;
  accumulated += w_minus_1;
  accumulated -= Polynomial({0.0, 0.0, 3.0});
  accumulated *= Polynomial({2.0});
  accumulated *= 0.5;
  EXPECT_EQ(accumulated.coefficients(), (std::vector<double>{0.0, 2.0, -3.0}));
}

// (p q)(w) against p(w) q(w) in long double: the product's coefficient
// rounding (gamma_{m+1} sum |a_i||b_j| |w|^(i+j)) plus its evaluation.
TEST(PolynomialTest, ProductAndSumMatchPointwiseWithinTheirBounds) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> point(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Polynomial p = RandomPolynomial(1 + trial % 12, rng);
    const Polynomial q = RandomPolynomial(1 + (trial * 7) % 12, rng);
    const Polynomial product = p * q;
    const Polynomial sum = p + q;
    const int m = std::min(p.Degree(), q.Degree());
    for (int i = 0; i < 20; ++i) {
      const double w = point(rng);
      const long double exact_product = EvaluateLongDouble(p, w) * EvaluateLongDouble(q, w);
      const double product_bound = RoundingGamma(m + 1) * AbsoluteValueSum(p, w) * AbsoluteValueSum(q, w) * 1.01 +
                                   product.EvaluationErrorBound(w);
      EXPECT_LE(std::abs(product.Evaluate(w) - exact_product), product_bound) << trial;
      const long double exact_sum = EvaluateLongDouble(p, w) + EvaluateLongDouble(q, w);
      const double sum_bound =
          kUnitRoundoff * (AbsoluteValueSum(p, w) + AbsoluteValueSum(q, w)) * 1.01 + sum.EvaluationErrorBound(w);
      EXPECT_LE(std::abs(sum.Evaluate(w) - exact_sum), sum_bound) << trial;
    }
  }
}

// The planner's visibility constraints are built as (e3^T c)^2 zeta^2 -
// (e1^T c)^2 from vector polynomials c(w); check one pointwise.
TEST(PolynomialTest, ConstraintShapedProductMatchesPointwise) {
  const Polynomial c1({0.2, -1.1, 0.7, 0.05});
  const Polynomial c3({1.5, 0.3, -0.4, 0.2});
  const double zeta = 0.6;
  const Polynomial constraint = c3 * c3 * (zeta * zeta) - c1 * c1;
  EXPECT_EQ(constraint.Degree(), 6);
  for (int i = 0; i <= 100; ++i) {
    const double w = i / 100.0;
    const long double e1 = EvaluateLongDouble(c1, w);
    const long double e3 = EvaluateLongDouble(c3, w);
    const long double expected = e3 * e3 * zeta * zeta - e1 * e1;
    EXPECT_NEAR(constraint.Evaluate(w), expected, 1e-14) << w;
  }
}

// The stated bound covers the actual rounding of Horner's rule, and is
// within three orders of magnitude of the worst rounding observed on
// ill-conditioned points (near clustered roots), i.e. it is not vacuous.
TEST(PolynomialTest, EvaluationErrorBoundCoversLongDoubleEvaluation) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> point(0.0, 1.0);
  double worst_ratio = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const int degree = 1 + trial % 24;
    const Polynomial p = trial % 2 == 0 ? RandomPolynomial(degree, rng) : RandomProductOfQuadratics(degree, rng);
    for (int i = 0; i < 200; ++i) {
      const double w = point(rng);
      const long double error = std::abs(p.Evaluate(w) - EvaluateLongDouble(p, w));
      const double bound = p.EvaluationErrorBound(w);
      EXPECT_LE(error, bound * (1.0L - kLongDoubleRelativeRoundoff)) << trial << " " << w;
      worst_ratio = std::max(worst_ratio, static_cast<double>(error / bound));
    }
  }
  EXPECT_GT(worst_ratio, 1e-3);
  EXPECT_EQ(Polynomial({3.0}).EvaluationErrorBound(0.7), 0.0);
}

// Compensated Horner against binary128: within its bound, which is that of
// double-double (u |p| + gamma_2n^2 sum |a_k| |w|^k), also where Horner's own
// error is a large multiple of |p| (near clustered roots).
TEST(PolynomialTest, AccurateEvaluationIsWithinItsBound) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> point(0.0, 1.0);
  int ill_conditioned = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const int degree = 1 + trial % 24;
    const Polynomial p = trial % 2 == 0 ? RandomPolynomial(degree, rng) : RandomProductOfQuadratics(degree, rng);
    for (int i = 0; i < 200; ++i) {
      const double w = point(rng);
      const PolynomialValue accurate = p.EvaluateAccurately(w);
      const Quad exact = EvaluateQuad(p, w);
      EXPECT_LE(QuadAbs(static_cast<Quad>(accurate.value) - exact), static_cast<Quad>(accurate.error_bound))
          << trial << " " << w;
      EXPECT_LE(accurate.error_bound, 4 * kUnitRoundoff * std::abs(accurate.value) + 1e-28 * AbsoluteValueSum(p, w));
      if (QuadAbs(static_cast<Quad>(p.Evaluate(w)) - exact) > 1e3 * kUnitRoundoff * QuadAbs(exact)) ++ill_conditioned;
    }
  }
  EXPECT_GT(ill_conditioned, 100);  // the set does exercise cancellation
  EXPECT_EQ(Polynomial({3.0}).EvaluateAccurately(0.7).value, 3.0);
  EXPECT_EQ(Polynomial({3.0}).EvaluateAccurately(0.7).error_bound, 0.0);
}

// --- Bernstein form ---------------------------------------------------------

TEST(IntervalMinimumTest, BernsteinFormOfKnownPolynomials) {
  // w^n has coefficients (0, ..., 0, 1); 1 has all ones; w has i / n.
  const BernsteinForm power = ToBernsteinOnUnitInterval(Polynomial({0.0, 0.0, 0.0, 0.0, 1.0}));
  EXPECT_EQ(power.coefficients, (std::vector<double>{0.0, 0.0, 0.0, 0.0, 1.0}));
  const BernsteinForm one = ToBernsteinOnUnitInterval(Polynomial({1.0}));
  EXPECT_EQ(one.coefficients, std::vector<double>{1.0});
  EXPECT_EQ(one.error_bounds, std::vector<double>{0.0});
  // w, padded to degree 6 by a negligible w^6 term: b_i = i / 6.
  const BernsteinForm line = ToBernsteinOnUnitInterval(Polynomial({0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1e-300}));
  for (size_t i = 0; i <= 6; ++i) {
    EXPECT_NEAR(line.coefficients[i], static_cast<double>(i) / 6.0, line.error_bounds[i]);
    EXPECT_LE(line.error_bounds[i], 2e-15);  // 2 gamma_8 * 1
  }
}

// The compensated conversion against a __float128 reference (113-bit
// significand: its own error, ~40 2^-113 sum |a_k|, is 1e-3 of the smallest
// bound), and far below the plain conversion's a priori bound
// 2 gamma_{i+2} sum |a_k|: of the order of double-double arithmetic.
TEST(IntervalMinimumTest, BernsteinCoefficientsMatchQuadPrecisionWithinTheStatedBound) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int degree = 1 + trial % kMaxCertifiedDegree;
    const Polynomial p = trial % 2 == 0 ? RandomPolynomial(degree, rng) : RandomProductOfQuadratics(degree, rng);
    const BernsteinForm form = ToBernsteinOnUnitInterval(p);
    EXPECT_EQ(form.coefficients[0], p.Coefficient(0));
    EXPECT_EQ(form.error_bounds[0], 0.0);
    for (int i = 0; i <= degree; ++i) {
      const double b = form.coefficients[static_cast<size_t>(i)];
      const double bound = form.error_bounds[static_cast<size_t>(i)];
      EXPECT_LE(bound, 4 * kUnitRoundoff * std::abs(b) + 1e-26 * SumOfAbsCoefficients(p)) << trial << " " << i;
      // C(i, k) / C(n, k) by the product formula.
      Quad exact = 0;
      Quad ratio = 1;
      for (int k = 0; k <= i; ++k) {
        exact += ratio * static_cast<Quad>(p.Coefficient(k));
        ratio *= static_cast<Quad>(i - k) / static_cast<Quad>(degree - k);
      }
      EXPECT_LE(QuadAbs(static_cast<Quad>(b) - exact), static_cast<Quad>(bound)) << trial << " " << i;
    }
  }
}

// Convex hull: min b - bound <= p(w) <= max b + bound on [0, 1], equality at the ends.
TEST(IntervalMinimumTest, BernsteinCoefficientsEncloseTheValues) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const Polynomial p = RandomProductOfQuadratics(1 + trial % 24, rng);
    const BernsteinForm form = ToBernsteinOnUnitInterval(p);
    double lower = std::numeric_limits<double>::infinity();
    double upper = -lower;
    for (size_t i = 0; i < form.coefficients.size(); ++i) {
      lower = std::min(lower, form.coefficients[i] - form.error_bounds[i]);
      upper = std::max(upper, form.coefficients[i] + form.error_bounds[i]);
    }
    for (int i = 0; i <= 1000; ++i) {
      const long double value = EvaluateLongDouble(p, i / 1000.0);
      EXPECT_GE(value, lower) << trial;
      EXPECT_LE(value, upper) << trial;
    }
    EXPECT_EQ(form.coefficients.front(), p.Coefficient(0));
    EXPECT_NEAR(form.coefficients.back(), EvaluateLongDouble(p, 1.0), form.error_bounds.back());
  }
}

// De Casteljau in binary128 (the reference for SplitAtMidpoint).
std::pair<std::vector<Quad>, std::vector<Quad>> SplitQuad(std::vector<Quad> b) {
  const size_t n = b.size() - 1;
  std::vector<Quad> left(n + 1), right(n + 1);
  left[0] = b[0];
  right[n] = b[n];
  for (size_t level = 1; level <= n; ++level) {
    for (size_t i = 0; i + level <= n; ++i) b[i] = (b[i] + b[i + 1]) / 2;
    left[level] = b[0];
    right[n - level] = b[n - level];
  }
  return {left, right};
}

// Forty random halvings of exact random coefficients (zero initial bounds,
// so every bit of the bound must come from the subdivision's own rounding),
// against binary128.
TEST(IntervalMinimumTest, SplitAtMidpointBoundsCoverItsRounding) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> coefficient(-1.0, 1.0);
  std::bernoulli_distribution go_left(0.5);
  for (int trial = 0; trial < 100; ++trial) {
    const size_t n = 1 + trial % 24;
    BernsteinForm form{std::vector<double>(n + 1), std::vector<double>(n + 1, 0.0)};
    for (double& c : form.coefficients) c = coefficient(rng);
    std::vector<Quad> exact(form.coefficients.begin(), form.coefficients.end());
    for (int depth = 0; depth < 40; ++depth) {
      const bool left = go_left(rng);
      auto [left_form, right_form] = SplitAtMidpoint(form);
      auto [left_exact, right_exact] = SplitQuad(exact);
      form = left ? left_form : right_form;
      exact = left ? left_exact : right_exact;
      for (size_t i = 0; i <= n; ++i) {
        EXPECT_LE(QuadAbs(static_cast<Quad>(form.coefficients[i]) - exact[i]), static_cast<Quad>(form.error_bounds[i]))
            << trial << " " << depth << " " << i;
        // Not vacuous: at most 2u per level of the largest coefficient.
        EXPECT_LE(form.error_bounds[i], 2.1 * kUnitRoundoff * (depth + 1) * static_cast<double>(n));
      }
    }
  }
}

// The lower bound is tight where the minimum is an end: p decreasing on
// [0, 1], min p = p(1) = sum a_k (rounding in every Bernstein coefficient and
// in the value), against binary128.
TEST(IntervalMinimumTest, BoundsAreRigorousAndTightAtAnEnd) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> magnitude(0.01, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int degree = 1 + trial % 12;
    std::vector<double> a(static_cast<size_t>(degree) + 1);
    a[0] = magnitude(rng) * degree;
    for (int k = 1; k <= degree; ++k) a[static_cast<size_t>(k)] = -magnitude(rng) / 3.0;
    const Polynomial p(a);
    const IntervalMinimum m = MinimumOnUnitInterval(p);
    const Quad exact = EvaluateQuad(p, 1.0);
    SCOPED_TRACE(trial);
    EXPECT_EQ(m.w, 1.0);
    EXPECT_LE(static_cast<Quad>(m.lower_bound), exact);
    EXPECT_GE(static_cast<Quad>(m.upper_bound), exact);
    EXPECT_LE(m.upper_bound - m.lower_bound, 8 * kUnitRoundoff * std::abs(m.value) + 1e-28);
  }
}

// --- MinimumOnUnitInterval: closed forms -------------------------------------

TEST(IntervalMinimumTest, ConstantAndLinear) {
  const IntervalMinimum constant = MinimumOnUnitInterval(Polynomial({-2.5}));
  EXPECT_EQ(constant.value, -2.5);
  EXPECT_EQ(constant.lower_bound, -2.5);
  EXPECT_EQ(constant.upper_bound, -2.5);
  EXPECT_EQ(MinimumOnUnitInterval(Polynomial()).value, 0.0);

  const Polynomial decreasing({2.0, -3.0});
  const IntervalMinimum at_one = MinimumOnUnitInterval(decreasing);
  ExpectCertifiedMinimum(decreasing, at_one, -1.0, 0.0, 0.0);
  EXPECT_EQ(at_one.w, 1.0);
  const Polynomial increasing({0.25, 3.0});
  const IntervalMinimum at_zero = MinimumOnUnitInterval(increasing);
  ExpectCertifiedMinimum(increasing, at_zero, 0.25, 0.0, 0.0);
  EXPECT_EQ(at_zero.w, 0.0);
}

TEST(IntervalMinimumTest, MinimaAtTheEnds) {
  // (w + 0.5)^2: vertex left of the interval, minimum 0.25 at w = 0.
  const Polynomial left = Polynomial::FromRoots({-0.5, -0.5});
  const IntervalMinimum at_zero = MinimumOnUnitInterval(left);
  ExpectCertifiedMinimum(left, at_zero, 0.25, 0.0, 0.0);
  EXPECT_EQ(at_zero.w, 0.0);
  // (w - 1.5)^2 = 2.25 - 3 w + w^2: minimum 0.25 at w = 1.
  const Polynomial right = Polynomial::FromRoots({1.5, 1.5});
  const IntervalMinimum at_one = MinimumOnUnitInterval(right);
  ExpectCertifiedMinimum(right, at_one, 0.25, 0.0, 0.0);
  EXPECT_EQ(at_one.w, 1.0);
  // -(w - 0.4)^2 (a maximum inside): the minimum -0.36 is at the farther end.
  const Polynomial cap = Polynomial::FromRoots({0.4, 0.4}, -1.0);
  const double uncertainty = FromRootsRounding({0.4, 0.4});
  const IntervalMinimum far_end = MinimumOnUnitInterval(cap);
  ExpectCertifiedMinimum(cap, far_end, -0.36, uncertainty, uncertainty + ValueTolerance(0.36));
  EXPECT_EQ(far_end.w, 1.0);
}

TEST(IntervalMinimumTest, CubicMinimumAtInverseSquareRootOfThree) {
  const Polynomial p({0.0, -1.0, 0.0, 1.0});  // w^3 - w
  const IntervalMinimum m = MinimumOnUnitInterval(p);
  // The closed form rounds three times in double.
  const double expected = -2.0 / (3.0 * std::sqrt(3.0));
  const double uncertainty = 3 * kUnitRoundoff;
  ExpectCertifiedMinimum(p, m, expected, uncertainty, uncertainty + ValueTolerance(expected));
  EXPECT_NEAR(m.w, 1.0 / std::sqrt(3.0), kSimpleArgminTolerance);
}

// (w - a)^2 (w - b)^2 + c: minimum c at both a and b.
TEST(IntervalMinimumTest, TwoEqualMinimaOfASquaredQuadraticPlusConstant) {
  for (const auto& [a, b] : {std::pair{0.25, 0.75}, std::pair{0.3, 0.7}, std::pair{0.0, 1.0}, std::pair{0.1, 0.15}}) {
    for (const double c : {0.125, -3.0, 1e-9}) {
      const Polynomial p = Polynomial::FromRoots({a, a, b, b}) + Polynomial({c});
      // The coefficients of FromRoots, and the constant term when c is added.
      const double uncertainty = FromRootsRounding({a, a, b, b}) + 2 * kUnitRoundoff * std::abs(p.Coefficient(0));
      const IntervalMinimum m = MinimumOnUnitInterval(p);
      ExpectCertifiedMinimum(p, m, c, uncertainty, uncertainty + ValueTolerance(c));
      EXPECT_LE(std::min(std::abs(m.w - a), std::abs(m.w - b)), 1e-7) << a << " " << b << " " << c;
    }
  }
}

TEST(IntervalMinimumTest, DoubleRootInsideGivesZeroAtOneHalf) {
  // (w - 0.5)^2 (w^2 + 1): exact coefficients, minimum exactly 0 at 0.5.
  const Polynomial p = Polynomial::FromRoots({0.5, 0.5}) * Polynomial({1.0, 0.0, 1.0});
  EXPECT_EQ(p.coefficients(), (std::vector<double>{0.25, -1.0, 1.25, -1.0, 1.0}));
  const IntervalMinimum m = MinimumOnUnitInterval(p);
  ExpectCertifiedMinimum(p, m, 0.0, 0.0, ValueTolerance(0.0));
  EXPECT_NEAR(m.w, 0.5, kSimpleArgminTolerance);
}

// Flat minima: p' has a multiple root; the value is resolved to the value
// tolerance, the argmin only to where p' drops below its rounding,
// (u scale)^(1/3) ~ 1e-5 for a quartic.
TEST(IntervalMinimumTest, FlatMinimaOfPowers) {
  for (const double root : {0.3, 0.5, 0.0, 1.0}) {
    const Polynomial quartic = Polynomial::FromRoots({root, root, root, root});
    const double uncertainty = FromRootsRounding({root, root, root, root});
    const IntervalMinimum m = MinimumOnUnitInterval(quartic);
    ExpectCertifiedMinimum(quartic, m, 0.0, uncertainty, uncertainty + kMinimumValueTolerance);
    EXPECT_NEAR(m.w, root, 1e-4) << root;
  }
  // (w - 0.5)^24 has exact coefficients C(24, k) 2^(k - 24) and minimum 0.
  const Polynomial power = Polynomial::FromRoots(std::vector<double>(24, 0.5));
  EXPECT_EQ(power.Degree(), 24);
  const IntervalMinimum m = MinimumOnUnitInterval(power);
  ExpectCertifiedMinimum(power, m, 0.0, 0.0, kMinimumValueTolerance);
}

// T_n(2w - 1) reaches -1 at w = (1 + cos((2k + 1) pi / n)) / 2. Its monomial
// coefficients are integers up to ~7e15 at n = 22, still exact in double but
// ill-conditioned (Horner's bound at w = 1 is ~1e2 at n = 22): the compensated
// Bernstein conversion and evaluation keep the minimum exact.
TEST(IntervalMinimumTest, ShiftedChebyshevMinimaAreMinusOne) {
  constexpr int kMaxExactChebyshevDegree = 22;
  // Newton on p' places the argmin to ~1e-13 here (measured 8e-14), though
  // p'(w) rounds with the coefficients; p'' ~ 4 n^2 makes p(w) + 1 second
  // order in that error.
  constexpr double kArgminTolerance = 1e-12;
  for (int n = 1; n <= kMaxExactChebyshevDegree; ++n) {
    const Polynomial p = ShiftedChebyshev(n);
    ASSERT_LT(p.MaxAbsCoefficient(), 0x1p53);
    const IntervalMinimum m = MinimumOnUnitInterval(p);
    std::vector<double> minimizers;
    for (int k = 0; k < n; ++k) minimizers.push_back(0.5 * (1.0 + std::cos((2 * k + 1) * std::numbers::pi / n)));
    SCOPED_TRACE(n);
    ExpectCertifiedMinimum(p, m, -1.0, 0.0, ValueTolerance(1.0));
    EXPECT_LE(DistanceToNearest(m.w, minimizers), kArgminTolerance);
    // The trigonometric form at w, independent of the coefficients.
    EXPECT_NEAR(std::cos(n * std::acos(2.0 * m.w - 1.0)), -1.0, 1e-12);
  }
}

// 1e6 (w - a)^2 (w - b)^2 + 1e-6 and its mirror 1e-6 (...) + 1e6: coefficients
// spanning twelve decades; the minimum against the closed form.
TEST(IntervalMinimumTest, CoefficientsSpanningTwelveDecades) {
  const Polynomial shape = Polynomial::FromRoots({0.25, 0.25, 0.75, 0.75});  // exact
  const Polynomial steep = 1e6 * shape + Polynomial({1e-6});
  // Only 35156.25 + 1e-6 rounds.
  const double steep_uncertainty = 2 * kUnitRoundoff * steep.Coefficient(0);
  const IntervalMinimum m = MinimumOnUnitInterval(steep);
  ExpectCertifiedMinimum(steep, m, 1e-6, steep_uncertainty, steep_uncertainty + ValueTolerance(1e-6));
  EXPECT_LE(std::min(std::abs(m.w - 0.25), std::abs(m.w - 0.75)), kSimpleArgminTolerance);
  // Far inside the gap target (1e-6 here): the gap is the rounding of the
  // Bernstein form, a few gamma_6 sum |a_k|.
  EXPECT_LT(m.upper_bound - m.lower_bound, 1e-13 * SumOfAbsCoefficients(steep));

  // Relative to |value| = 1e6 the 3.5e-8 variation is below the value
  // tolerance (2.5e-13 * 1e6): the minimum is resolved to that, not further.
  const Polynomial shallow = 1e-6 * shape + Polynomial({1e6});
  const double shallow_uncertainty = 2 * kUnitRoundoff * 1e6 + FromRootsRounding({0.25, 0.25, 0.75, 0.75});
  const IntervalMinimum s = MinimumOnUnitInterval(shallow);
  ExpectCertifiedMinimum(shallow, s, 1e6, shallow_uncertainty,
                         shallow_uncertainty + kMinimumValueTolerance * (1.0 + 1e6));

  // A quadratic 1e6 (w - 0.4)^2 + 1e-6 whose double coefficients define a
  // minimum c0 - c1^2 / (4 c2) at -c1 / (2 c2), exact here in long double.
  const Polynomial quadratic({1e6 * 0.16 + 1e-6, -1e6 * 0.8, 1e6});
  const long double c0 = quadratic.Coefficient(0), c1 = quadratic.Coefficient(1), c2 = quadratic.Coefficient(2);
  const double expected = static_cast<double>(c0 - c1 * c1 / (4 * c2));
  const IntervalMinimum q = MinimumOnUnitInterval(quadratic);
  ExpectCertifiedMinimum(quadratic, q, expected, 0.0, ValueTolerance(expected));
  EXPECT_NEAR(q.w, static_cast<double>(-c1 / (2 * c2)), kSimpleArgminTolerance);
}

// The same polynomial scaled by 1e-6 and 1e6: scaled values.
TEST(IntervalMinimumTest, ScaleInvariance) {
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Polynomial p = RandomPolynomial(4 + trial % 17, rng);
    const IntervalMinimum reference = MinimumOnUnitInterval(p);
    for (const double scale : {1e-6, 1e6}) {
      const IntervalMinimum scaled = MinimumOnUnitInterval(scale * p);
      EXPECT_NEAR(scaled.value / scale, reference.value, 1e-12 * (1.0 + std::abs(reference.value))) << trial;
      EXPECT_LE(scaled.value - scaled.lower_bound, GapTarget(scale * p)) << trial;
    }
  }
}

// q^2 + c with q of degree 12 (roots k / 13): degree 24, minimum c at the
// roots of q up to the rounding of the product (gamma_13 (sum |q_k|)^2) and
// of adding c.
TEST(IntervalMinimumTest, HighDegreeSquarePlusConstant) {
  std::vector<double> roots;
  for (int k = 1; k <= 12; ++k) roots.push_back(k / 13.0);
  const Polynomial q = Polynomial::FromRoots(roots);
  const double c = 1e-3;
  const Polynomial p = q * q + Polynomial({c});
  ASSERT_EQ(p.Degree(), 24);
  const double sum_q = SumOfAbsCoefficients(q);
  const double uncertainty = RoundingGamma(13) * sum_q * sum_q + 2 * kUnitRoundoff * c;
  const IntervalMinimum m = MinimumOnUnitInterval(p);
  ExpectCertifiedMinimum(p, m, c, uncertainty, uncertainty + ValueTolerance(c));
  EXPECT_LE(std::abs(q.Evaluate(m.w)), std::sqrt(2 * uncertainty));
}

// --- MinimumOnUnitInterval: properties ----------------------------------------

// The brief's acceptance test: dense sampling never beats the certified
// minimum, and the certified minimum is at least as good as sampling.
TEST(IntervalMinimumTest, NeverBeatenByDenseSampling) {
  std::mt19937_64 rng(20240601);
  int worst_boxes = 0;
  for (int trial = 0; trial < kRandomPolynomialCount; ++trial) {
    const int degree = 1 + trial % 24;
    const Polynomial p = trial % 2 == 0 ? RandomPolynomial(degree, rng) : RandomProductOfQuadratics(degree, rng);
    const IntervalMinimum m = MinimumOnUnitInterval(p);
    const SampledMinimum sampled = SampleMinimum(p);
    SCOPED_TRACE(trial);
    // The brief's criterion, on the samples as a caller computes them.
    EXPECT_GE(sampled.value, m.value - kSamplingRelativeTolerance * (1.0 + std::abs(m.value)));
    // At least as good as sampling: within the value tolerance of the exact
    // sampled minimum (kBeatsSamplingTolerance), and, rigorously, within the
    // gap target of it.
    EXPECT_LE(m.value, sampled.lower + kBeatsSamplingTolerance * (1.0 + std::abs(m.value)));
    EXPECT_LE(m.value, sampled.upper + GapTarget(p));
    // Rigorous: lower_bound <= min p <= min_i p(w_i) <= sampled.upper.
    EXPECT_LE(m.lower_bound, sampled.upper);
    EXPECT_LE(m.lower_bound, m.value);
    EXPECT_LE(m.value, m.upper_bound);
    EXPECT_LE(m.value - m.lower_bound, GapTarget(p));
    const long double at_w = EvaluateLongDouble(p, m.w);
    EXPECT_GE(at_w + LongDoubleErrorBound(p, m.w), m.lower_bound);
    EXPECT_LE(at_w - LongDoubleErrorBound(p, m.w), m.upper_bound);
    worst_boxes = std::max(worst_boxes, m.box_count);
  }
  EXPECT_LT(worst_boxes, kBoxBudget);
}

// --- RealRootsOnUnitInterval ----------------------------------------------------

// Each root within tolerance, or, for simple roots of ill-conditioned
// polynomials, within the conditioning bound 4 EvaluationErrorBound / |p'|
// (the refinement stops where |p| drops below its rounding; the coefficients'
// own rounding moves the exact roots by as much).
void ExpectRoots(const Polynomial& p, const std::vector<double>& expected, double tolerance) {
  const std::vector<double> roots = RealRootsOnUnitInterval(p);
  ASSERT_EQ(roots.size(), expected.size());
  const Polynomial dp = p.Derivative();
  for (size_t i = 0; i < roots.size(); ++i) {
    const double conditioning = 4 * p.EvaluationErrorBound(expected[i]) / std::abs(dp.Evaluate(expected[i]));
    EXPECT_NEAR(roots[i], expected[i], std::max(tolerance, conditioning)) << i;
  }
}

TEST(IntervalMinimumRootsTest, SimpleRootsFromKnownRoots) {
  ExpectRoots(Polynomial::FromRoots({0.1, 0.35, 0.6, 0.85}, -2.0), {0.1, 0.35, 0.6, 0.85}, kSimpleArgminTolerance);
  ExpectRoots(Polynomial::FromRoots({-0.5, 0.3, 1.2, 2.0}), {0.3}, kSimpleArgminTolerance);
  ExpectRoots(Polynomial({0.5, -1.0}), {0.5}, 0.0);
}

TEST(IntervalMinimumRootsTest, RootsAtTheEndsAreExact) {
  const std::vector<double> roots = RealRootsOnUnitInterval(Polynomial::FromRoots({0.0, 0.5, 1.0}));
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_EQ(roots[0], 0.0);
  EXPECT_NEAR(roots[1], 0.5, kSimpleArgminTolerance);
  EXPECT_EQ(roots[2], 1.0);
}

TEST(IntervalMinimumRootsTest, MultipleRootsAreReportedOnce) {
  // Exact double root, inexact double root, triple root, double root at an end.
  ExpectRoots(Polynomial::FromRoots({0.25, 0.5, 0.5, 0.75}), {0.25, 0.5, 0.75}, 1e-7);
  ExpectRoots(Polynomial::FromRoots({0.2, 0.3, 0.3, 0.9}), {0.2, 0.3, 0.9}, 1e-7);
  ExpectRoots(Polynomial::FromRoots({0.4, 0.4, 0.4, 0.8}), {0.4, 0.8}, 1e-4);
  ExpectRoots(Polynomial::FromRoots({0.0, 0.0, 0.6}), {0.0, 0.6}, kSimpleArgminTolerance);
  ExpectRoots(Polynomial::FromRoots(std::vector<double>(24, 0.5)), {0.5}, 0.05);
}

TEST(IntervalMinimumRootsTest, NoRoots) {
  EXPECT_TRUE(RealRootsOnUnitInterval(Polynomial()).empty());
  EXPECT_TRUE(RealRootsOnUnitInterval(Polynomial({2.0})).empty());
  EXPECT_TRUE(RealRootsOnUnitInterval(Polynomial::FromRoots({0.5, 0.5}) + Polynomial({1e-3})).empty());
  EXPECT_TRUE(RealRootsOnUnitInterval(Polynomial::FromRoots({-0.5, 1.5, 1.0 + 1e-9})).empty());
}

// T_n(2w - 1) vanishes at w = (1 + cos((2k + 1) pi / (2n))) / 2, k = 0..n-1:
// simple roots of exact coefficients, located by compensated evaluation to a
// few ulps even where Horner's rounding is 1e2 (n = 22).
TEST(IntervalMinimumRootsTest, ShiftedChebyshevRoots) {
  for (int n = 1; n <= 22; ++n) {
    std::vector<double> expected;
    for (int k = n - 1; k >= 0; --k)
      expected.push_back(0.5 * (1.0 + std::cos((2 * k + 1) * std::numbers::pi / (2 * n))));
    SCOPED_TRACE(n);
    const std::vector<double> roots = RealRootsOnUnitInterval(ShiftedChebyshev(n));
    ASSERT_EQ(roots.size(), expected.size());
    for (size_t i = 0; i < roots.size(); ++i) EXPECT_NEAR(roots[i], expected[i], 4e-15) << i;
  }
}

// Random roots in [0, 1] at least 0.05 apart (|p'| at a root >= ~1e-6), plus
// roots outside; every one found once, nothing else.
TEST(IntervalMinimumRootsTest, RandomKnownRoots) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> inside(0.0, 1.0);
  std::uniform_real_distribution<double> outside(1.05, 2.0);
  std::uniform_real_distribution<double> leading(0.5, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> roots;
    const int count = 1 + trial % 8;
    while (static_cast<int>(roots.size()) < count) {
      const double r = inside(rng);
      if (DistanceToNearest(r, roots) >= 0.05) roots.push_back(r);
    }
    std::vector<double> all = roots;
    for (int k = 0; k < trial % 4; ++k) all.push_back(k % 2 == 0 ? outside(rng) : -outside(rng) + 1.0);
    std::sort(roots.begin(), roots.end());
    const Polynomial p = Polynomial::FromRoots(all, trial % 2 == 0 ? leading(rng) : -leading(rng));
    SCOPED_TRACE(trial);
    ExpectRoots(p, roots, 1e-9);
  }
}

// Random polynomials (no known roots): every sign change between 2 10^4
// samples, certain under compensated evaluation, holds a reported root, and
// every reported root is a zero of p up to rounding.
TEST(IntervalMinimumRootsTest, EveryCertainSampledSignChangeHoldsARoot) {
  constexpr int kRootSamples = 20000;
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    const int degree = 1 + trial % 24;
    const Polynomial p = trial % 2 == 0 ? RandomPolynomial(degree, rng) : RandomProductOfQuadratics(degree, rng);
    const std::vector<double> roots = RealRootsOnUnitInterval(p);
    SCOPED_TRACE(trial);
    // Simple roots are refined to a bracket of kMinimumBoxWidth, or until p
    // is below its rounding; clusters to where p cannot be told from 0.
    const Polynomial dp = p.Derivative();
    for (const double root : roots) {
      const double slack = p.EvaluationErrorBound(root) + 2 * kMinimumBoxWidth * std::abs(dp.Evaluate(root));
      EXPECT_LE(std::abs(p.EvaluateAccurately(root).value), slack) << root;
    }
    int previous_sign = 0;
    double previous_w = 0.0;
    for (int i = 0; i <= kRootSamples; ++i) {
      const double w = static_cast<double>(i) / kRootSamples;
      const PolynomialValue value = p.EvaluateAccurately(w);
      const int sign = value.value > value.error_bound ? 1 : (value.value < -value.error_bound ? -1 : 0);
      if (sign == 0) continue;
      if (sign == -previous_sign) {
        EXPECT_TRUE(std::any_of(roots.begin(), roots.end(), [&](double r) { return r >= previous_w && r <= w; }))
            << "[" << previous_w << ", " << w << "]";
      }
      previous_sign = sign;
      previous_w = w;
    }
  }
}

TEST(MinimumOfRatio, KnownFunction) {
  // ((w - 0.3)^2 + 1) / (1 + w): the derivative's numerator
  // 2 (w - 0.3)(1 + w) - ((w - 0.3)^2 + 1) = w^2 + 2 w - 1.69 vanishes at
  // w* = -1 + sqrt(2.69), inside [0, 1], where the ratio is smallest.
  const Polynomial numerator(std::vector<double>{1.09, -0.6, 1.0});
  const Polynomial denominator(std::vector<double>{1.0, 1.0});
  const double w_star = -1.0 + std::sqrt(2.69);
  const double expected = ((w_star - 0.3) * (w_star - 0.3) + 1.0) / (1.0 + w_star);
  const RatioMinimum minimum = MinimumOfRatio(numerator, denominator);
  EXPECT_NEAR(minimum.w, w_star, 1e-12);
  EXPECT_NEAR(minimum.value, expected, 1e-14);
}

}  // namespace
}  // namespace vsplan
