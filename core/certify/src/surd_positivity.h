#pragma once
// Proofs that f(w) = A(w) + B(w) sqrt(S(w)) >= 0 for every w in [0, 1], where
// A, B, S are interval polynomials (interval_polynomial.h) and S >= 0 (a sum
// of squares); B = 0 is the polynomial case. Every constraint atom of a
// polynomial path, compared with a level lambda, takes this form
// (atom_minima.cc): for the unified lens the pixel is N / (c_z + xi sqrt(S)),
// so g >= lambda is A + B sqrt(S) >= 0 once the depth is known positive.
//
// Method: subdivision of [0, 1] with the Bernstein forms of A, B, S and
// Q = A^2 - B^2 S on each box (Farouki & Rajan (1988); their hulls enclose
// the polynomials there). A box is proven when
//   - the hull of A and of B are >= 0 (both terms nonnegative), or
//   - the interval A + B sqrt(S) over the box is >= 0, or
//   - A >= 0 >= B and Q >= 0 (A >= |B| sqrt(S)), or
//   - A <= 0 <= B and Q <= 0 (|B| sqrt(S) >= |A|);
// the squared test Q never decides alone, so a common factor of A and B
// (which gives Q only double roots) cannot make a wrong proof. A box end
// where f is certainly negative refutes; a box narrower than
// kMinimumProofWidth that neither proves nor refutes is returned undecided.
// The Bernstein hulls converge quadratically in the box width, so a function
// whose minimum is a small positive value is proven in a few dozen boxes.

#include <utility>
#include <vector>

#include "interval_polynomial.h"

namespace vsplan {

struct SurdPolynomial {
  IntervalPolynomial rational;  // A
  IntervalPolynomial radical;   // B (the zero polynomial: f = A)
  IntervalPolynomial radicand;  // S >= 0 (unused when B = 0)
  bool has_radical = false;
};

inline constexpr double kMinimumProofWidth = 0x1p-30;
inline constexpr int kMaxProofBoxes = 4096;

struct PositivityProof {
  enum class Outcome { kProven, kRefuted, kUndecided };
  Outcome outcome = Outcome::kProven;
  double refuted_at = 0.0;  // kRefuted: f(refuted_at) < 0 certainly
  // kUndecided: the boxes left open (the rest of [0, 1] is proven).
  std::vector<std::pair<double, double>> undecided;
};

// f >= 0 on [0, 1]; with `strict`, f > 0 (every bound that proves a box is
// then > 0, not >= 0). Precondition: the degrees are at most
// kMaxCertifiedDegree (interval_minimum.h).
PositivityProof ProveNonnegativeOnUnitInterval(const SurdPolynomial& f, bool strict = false);

}  // namespace vsplan
