#pragma once
// Certified minimum and real roots of a polynomial on w in [0, 1], computed
// from the polynomial itself rather than by sampling.
//
// Method: the Bernstein form on [0, 1] and its de Casteljau subdivision
// (Farouki & Rajan, "Algorithms for polynomials in Bernstein form", CAGD 5
// (1988); Garloff, "The Bernstein algorithm", Interval Computations 2
// (1993)). On an interval [lo, hi], with t = (w - lo) / (hi - lo),
//   p(w) = sum_i b_i C(n, i) t^i (1 - t)^(n - i),
// and since the basis is nonnegative and sums to one,
//   min_i b_i <= p(w) <= max_i b_i   for w in [lo, hi]   (convex hull),
// with equality at the ends (b_0 = p(lo), b_n = p(hi)). The derivative's
// Bernstein coefficients are n (b_{i+1} - b_i) / (hi - lo), and the number of
// sign changes of b bounds the number of roots in (lo, hi) from above, with
// the same parity (Bernstein's form of Descartes' rule of signs).
//
// Every computed coefficient carries a rigorous bound on its rounding (see
// BernsteinForm), so the lower bounds below are rigorous for the polynomial
// the double coefficients define, under the rounding model of polynomial.h.
// Only the lower bounds and the signs that prune or isolate depend on these
// bounds; the argmin and the refined roots are found by ordinary Newton and
// bisection, which can only make them less accurate, never the bounds wrong.

#include <utility>
#include <vector>

#include "vsplan/core/path/polynomial.h"

namespace vsplan {

// The largest degree accepted: binomials C(n, k) stay exact doubles up to
// n = 56 (C(56, 28) < 2^53). The unified-lens image condition squares a surd
// and reaches 6 (2 sigma + tau) + 2 (constraint_atoms.cc).
inline constexpr int kMaxCertifiedDegree = 56;

// C(n, k), an exact double for 0 <= k <= n <= kMaxCertifiedDegree (checked).
double Binomial(int n, int k);

// The Bernstein coefficients of p on an interval as computed in double, each
// with a rigorous bound: |coefficients[i] - exact b_i| <= error_bounds[i].
struct BernsteinForm {
  std::vector<double> coefficients;
  std::vector<double> error_bounds;
};

// b_i = sum_{k <= i} [C(i, k) / C(n, k)] a_k on [0, 1] (Farouki & Rajan
// (1988)), as a compensated dot product (Ogita, Rump & Oishi, "Accurate sum
// and dot product", SIAM J. Sci. Comput. 26 (2005), Dot2) with each ratio
// split into a rounded part and its residual: as accurate as double-double,
//   error_bounds[i] = 2u |b_i| + 2u (gamma_{3i+3} (i + 4) + 2u) S_i,
//   S_i = sum_{k <= i} [C(i, k) / C(n, k)] |a_k|,
// where the factor 2 covers 1 / (1 - u) and the rounding of the bound. (The
// plain sum's a priori bound, gamma_{i+2} S_i, would be ~1e-13 S_i: too coarse
// for products whose values near a root are 1e-10 of their coefficients.)
// b_0 = a_0 exactly, with bound 0. Requires Degree() <= kMaxCertifiedDegree.
BernsteinForm ToBernsteinOnUnitInterval(const Polynomial& p);

// The Bernstein forms of p on the two halves [lo, mid] and [mid, hi] of the
// form's interval, by de Casteljau at t = 1/2 (Farouki & Rajan (1988)); the
// left b_0 and the right b_n are the parent's. Each new coefficient 0.5 (x + y)
// rounds once, by at most 2u of its computed magnitude, and carries the average
// of its parents' bounds plus that, rounded upward: the exact subdivision is a
// convex combination, so the bounds stay rigorous at every depth.
std::pair<BernsteinForm, BernsteinForm> SplitAtMidpoint(const BernsteinForm& form);

// The certified minimum of p over the continuous interval [0, 1]:
//   lower_bound <= min_{[0,1]} p <= upper_bound   (rigorous),
//   lower_bound <= value <= upper_bound,
// where value = p.EvaluateAccurately(w).value is p at the returned argmin w
// (compensated Horner: within ~u |value| + 1e-30 sum |a_k| of exact) and
// upper_bound = value + its error bound, rounded up (so min p <= value holds
// up to that rounding only). On exit
//   value - lower_bound <= kMinimumGapTolerance (1 + p.MaxAbsCoefficient())
// as long as the coefficients' rounding bounds stay below ~1/8 of that (they
// are ~u |b_i|, i.e. always for coefficients exact in double; shifted
// Chebyshev polynomials of degree 26, |a_k| ~ 7e18, still leave a gap of
// 1e-8) and kMaxMinimumBoxes is not reached. The bounds stay rigorous in every
// case; callers that need the gap compare value - lower_bound themselves.
//
// w is one argmin when the minimum is reached at several points. A simple
// (quadratic) minimum is located to ~1e-15; a flat one, where p - min behaves
// like |w - w*|^m, only to where p' drops below its rounding, about
// (u scale)^(1/(m-1)), e.g. ~1e-5 for (w - 0.3)^4.
struct IntervalMinimum {
  double value = 0.0;
  double w = 0.0;
  double lower_bound = 0.0;
  double upper_bound = 0.0;
  // Boxes (subintervals) examined by the branch and bound, the root included.
  int box_count = 0;
};

// The gap target relative to 1 + max_k |a_k| (the brief's acceptance bound).
inline constexpr double kMinimumGapTolerance = 1e-12;
// Improvements of the best value smaller than this times
// 1 + min(|best value|, max_k |a_k|) are not sought: a quarter of the gap
// target, and tight enough that value is within ~1e-12 (1 + |value|) of the
// exact minimum over any set of samples.
inline constexpr double kMinimumValueTolerance = 2.5e-13;
// Subintervals narrower than this are not split further (2^-50 < 1e-15).
inline constexpr double kMinimumBoxWidth = 0x1p-50;
// A budget on the boxes examined: random degree-24 polynomials need < 50,
// shifted Chebyshev polynomials (n / 2 equal minima) ~25 n.
inline constexpr int kMaxMinimumBoxes = 100000;

// Branch and bound on the Bernstein form, best first (lowest lower bound).
// The best value comes from p(0), p(1), every subdivision midpoint, and the
// local minima found by safeguarded Newton on p' in every box whose ends have
// p' < 0 < p' (as evaluated; once per local minimum). With
// threshold = best - (kMinimumValueTolerance (...) + rounding of best),
// a box is closed when
//   - min_i (b_i - bound_i) >= threshold: it holds nothing better;
//   - max_i b_i - min_i b_i <= 2 max_i bound_i: p varies less than its
//     rounding there, which subdivision would not reduce (its midpoint is
//     offered);
//   - the derivative's coefficients certify that p is monotone on it (its
//     minimum is then an end, already offered);
//   - it is narrower than kMinimumBoxWidth;
// and otherwise split at its midpoint (SplitAtMidpoint). lower_bound is the
// smallest min_i (b_i - bound_i), rounded down, over the closed boxes, which
// cover [0, 1]; each closed box adds at most the slack plus ~4 of its bounds
// to the gap. Requires p.IsFinite() and p.Degree() <= kMaxCertifiedDegree.
IntervalMinimum MinimumOnUnitInterval(const Polynomial& p);

// The real roots of p in [0, 1], increasing, each reported once. Depth-first
// subdivision: a box whose coefficients are all certainly of one sign holds no
// root; a box whose certain signs change exactly once (certain ends of
// opposite signs, uncertain coefficients only in between) holds exactly one
// simple root, refined by safeguarded Newton on p (compensated evaluation) to
// a bracket of kMinimumBoxWidth or until p is below its rounding bound. Boxes
// where p cannot be told from 0 (every |b_i| within its bound) or narrower
// than kMinimumBoxWidth are merged with adjacent ones into clusters, each
// reported once: a multiple root, or roots closer than the rounding can
// separate, located by bisection on the sign of p, else of p', else the
// cluster's middle (or an end of it where |p| is smaller). A root of
// multiplicity m is located to about (u scale)^(1/m), and a root of p may
// also stand for a near-double root that rounding turned into a complex pair.
// The zero polynomial returns no roots (every w is one). Requires
// p.IsFinite() and p.Degree() <= kMaxCertifiedDegree.
std::vector<double> RealRootsOnUnitInterval(const Polynomial& p);

// The minimum over w in [0, 1] of numerator(w) / denominator(w) and where:
// the smallest ratio at the ends and at the real roots of N' D - N D' (the
// derivative's numerator). Precondition: D > 0 on [0, 1]. The value is the
// ratio evaluated at floating-point candidates (an approximation of the
// minimum, not a certified bound: certificates use AtomMinima).
struct RatioMinimum {
  double value = 0.0;
  double w = 0.0;
};
RatioMinimum MinimumOfRatio(const Polynomial& numerator, const Polynomial& denominator);

}  // namespace vsplan
