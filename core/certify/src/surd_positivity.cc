#include "surd_positivity.h"

#include <vector>

namespace vsplan {

namespace {

// The Bernstein forms of A, B, S and Q = A^2 - B^2 S on [lo, hi].
struct ProofBox {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<Interval> a, b, s, q;
};

Interval SurdAt(const Interval& a, const Interval& b, const Interval& s) { return a + b * Sqrt(s); }

// x >= 0, or x > 0 when strict.
bool AtLeastZero(double x, bool strict) { return strict ? x > 0.0 : x >= 0.0; }

bool Proven(const ProofBox& box, bool has_radical, bool strict) {
  const Interval a = BernsteinHull(box.a);
  if (!has_radical) return AtLeastZero(a.lo(), strict);
  const Interval b = BernsteinHull(box.b);
  if (AtLeastZero(a.lo(), strict) && b.lo() >= 0.0) return true;
  if (AtLeastZero(SurdAt(a, b, BernsteinHull(box.s)).lo(), strict)) return true;
  const Interval q = BernsteinHull(box.q);
  if (a.lo() >= 0.0 && b.hi() <= 0.0 && AtLeastZero(q.lo(), strict)) return true;
  return a.hi() <= 0.0 && b.lo() >= 0.0 && AtLeastZero(-q.hi(), strict);
}

// f at a box end (the end Bernstein coefficients are the end values).
Interval EndValue(const ProofBox& box, bool has_radical, bool left) {
  const size_t i = left ? 0 : box.a.size() - 1;
  if (!has_radical) return box.a[i];
  return SurdAt(box.a[i], box.b[left ? 0 : box.b.size() - 1], box.s[left ? 0 : box.s.size() - 1]);
}

std::pair<ProofBox, ProofBox> Split(const ProofBox& box, bool has_radical) {
  const double mid = 0.5 * (box.lo + box.hi);
  std::pair<ProofBox, ProofBox> halves;
  halves.first.lo = box.lo, halves.first.hi = mid;
  halves.second.lo = mid, halves.second.hi = box.hi;
  SplitBernstein(box.a, &halves.first.a, &halves.second.a);
  if (has_radical) {
    SplitBernstein(box.b, &halves.first.b, &halves.second.b);
    SplitBernstein(box.s, &halves.first.s, &halves.second.s);
    SplitBernstein(box.q, &halves.first.q, &halves.second.q);
  }
  return halves;
}

}  // namespace

PositivityProof ProveNonnegativeOnUnitInterval(const SurdPolynomial& f, bool strict) {
  ProofBox root;
  root.a = BernsteinCoefficients(f.rational);
  if (f.has_radical) {
    root.b = BernsteinCoefficients(f.radical);
    root.s = BernsteinCoefficients(f.radicand);
    root.q = BernsteinCoefficients(f.rational * f.rational - f.radical * f.radical * f.radicand);
  }
  PositivityProof proof;
  std::vector<ProofBox> stack{std::move(root)};
  int boxes = 0;
  while (!stack.empty()) {
    ProofBox box = std::move(stack.back());
    stack.pop_back();
    ++boxes;
    if (Proven(box, f.has_radical, strict)) continue;
    for (const bool left : {true, false}) {
      const double end = EndValue(box, f.has_radical, left).hi();
      if (strict ? end <= 0.0 : end < 0.0) {
        proof.outcome = PositivityProof::Outcome::kRefuted;
        proof.refuted_at = left ? box.lo : box.hi;
        return proof;
      }
    }
    if (box.hi - box.lo <= kMinimumProofWidth || boxes >= kMaxProofBoxes) {
      proof.outcome = PositivityProof::Outcome::kUndecided;
      proof.undecided.emplace_back(box.lo, box.hi);
      continue;
    }
    auto [left, right] = Split(box, f.has_radical);
    stack.push_back(std::move(right));
    stack.push_back(std::move(left));
  }
  return proof;
}

}  // namespace vsplan
