// AtomMinima (constraint_atoms.h): a certified lower bound of every atom's
// minimum over w in [0, 1].
//
// Fast path (upper side). The atoms are sampled on a uniform grid, and the
// best sample of each is refined to the nearby zero of g' by safeguarded
// secant steps (atom_function.h on Dual<double>): the value reported and
// where. Nothing below trusts it.
//
// Proof (lower side). With lambda = value - gap, the atom compared with
// lambda is a surd polynomial f built in interval arithmetic from the path's
// coefficients (atom_polynomials.h), and f >= 0 on [0, 1] is proven by
// Bernstein subdivision (surd_positivity.h): then min g >= lambda. A box end
// where f < 0 shows a value below lambda that the fast path missed; the
// search restarts from there with a lower lambda. Boxes that the proof can
// neither prove nor refute (narrower than kMinimumProofWidth) are bounded by
// interval branch and bound on the atom itself (below), as is every atom
// whose proof runs out of restarts. Depth, obstacle and workspace atoms come
// first; an image or dead-zone atom is proven only if its feature's depth is
// certified > 0 (which makes every pixel bounded and D > 0), else it has no
// lower bound (-infinity).
//
// Interval branch and bound (Moore, Kearfott & Cloud, "Introduction to
// Interval Analysis", SIAM 2009, §6.2 and ch. 8; Hansen & Walster, "Global
// Optimization Using Interval Analysis", 2nd ed., 2004, ch. 12). On a box X
// (midpoint m), Dual2<Interval> at (X, 1, 0) encloses g, g' and g'' over X; a
// box is closed with the first lower bound of g over X that applies:
//   1. the natural enclosure min g(X) is within the gap of the best value;
//   2. g'(X) >= 0 (or <= 0): the minimum is g(lo) (or g(hi));
//   3. g''(X) <= 0: concave, the minimum is the smaller end value;
//   4. g''(X) >= 0: convex, g >= its tangent at the minimizer of g on X;
//   5. the mean-value or second-order Taylor form at m is within the gap;
// and otherwise it is split at m.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "atom_function.h"
#include "atom_polynomials.h"
#include "surd_positivity.h"
#include "vsplan/core/base/result.h"
#include "vsplan/core/certify/constraint_atoms.h"

namespace vsplan {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Samples that seed the values before any refinement.
constexpr int kGridIntervals = 16;
// Restarts of an atom's proof after a refutation (each lowers the value by
// more than the gap) before the interval branch and bound takes over.
constexpr int kMaxProofRestarts = 6;
// Interval branch and bound: boxes narrower than this are closed with the
// bound they have (2^-40 ~ 1e-12), and a budget on the boxes of one search;
// past either, boxes close with their (rigorous, only looser) bounds.
constexpr double kMinimumBoxWidth = 0x1p-40;
constexpr int kMaxBoxes = 20000;
constexpr int kMaxSecantSteps = 60;

struct Best {
  double value = kInfinity;
  double w = 0.0;
};

struct Box {
  double lo = 0.0;
  double hi = 1.0;
  std::vector<int> open;  // atom indices still to bound on this box
};

// The mean-value form g(m) + g'(X) (X - m) and the second-order Taylor form
// g(m) + g'(m) (X - m) + g''(X) (X - m)^2 / 2, each enclosing g over X
// (Moore, Kearfott & Cloud (2009) §6.4).
double MeanValueBound(const Dual2<Interval>& over_box, const Dual<Interval>& at_mid, const Interval& x_minus_m) {
  return (at_mid.value + over_box.first * x_minus_m).lo();
}

double SecondOrderBound(const Dual2<Interval>& over_box, const Dual<Interval>& at_mid, const Interval& x_minus_m) {
  return (at_mid.value + at_mid.derivative * x_minus_m + Interval(0.5) * over_box.second * Square(x_minus_m)).lo();
}

// The point w as the scalar T, seeded as the independent variable when T
// carries a derivative.
template <class T>
T AtPoint(double w) {
  return T(w);
}
template <>
Dual<Interval> AtPoint<Dual<Interval>>(double w) {
  return Dual<Interval>::Variable(Interval(w));
}

// Lazily computed evaluations of the open atoms of a box at one point.
template <class T>
class PointEvaluation {
 public:
  PointEvaluation(const CameraPath& path, const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms,
                  const std::vector<int>& open, double w)
      : path_(path), scene_(scene), atoms_(atoms), open_(open), w_(w) {}
  const T& operator[](size_t k) {
    if (values_.empty()) EvaluateAtomsAt(path_, scene_, atoms_, open_, AtPoint<T>(w_), &values_);
    return values_[k];
  }

 private:
  const CameraPath& path_;
  const PlanningScene& scene_;
  const std::vector<ConstraintAtom>& atoms_;
  const std::vector<int>& open_;
  double w_;
  std::vector<T> values_;
};

class AtomMinimumSearch {
 public:
  AtomMinimumSearch(const CameraPath& path, const PlanningScene& scene, const std::vector<ConstraintAtom>& atoms,
                    MinimumProofMethod method)
      : path_(path),
        scene_(scene),
        atoms_(atoms),
        method_(method),
        polynomials_(path, scene),
        best_(atoms.size()),
        lower_(atoms.size(), kInfinity),
        undefined_(atoms.size(), false) {}

  std::vector<AtomMinimum> Run() {
    SeedFromGrid();
    for (size_t a = 0; a < atoms_.size(); ++a) RefineNear(static_cast<int>(a), best_[a].w);
    euler_norm_positive_ = ProveNonnegativeOnUnitInterval(
                               {polynomials_.EulerNormSquared(), IntervalPolynomial(), IntervalPolynomial(), false},
                               /*strict=*/true)
                               .outcome == PositivityProof::Outcome::kProven;
    for (size_t a = 0; a < atoms_.size(); ++a)
      if (!NeedsDepth(atoms_[a])) Certify(static_cast<int>(a));
    for (size_t a = 0; a < atoms_.size(); ++a) {
      if (!NeedsDepth(atoms_[a])) continue;
      if (undefined_[a] || !(lower_[DepthAtomOf(static_cast<int>(a))] > 0.0)) {
        Abandon(static_cast<int>(a));
      } else {
        Certify(static_cast<int>(a));
      }
    }
    std::vector<AtomMinimum> minima;
    for (size_t a = 0; a < atoms_.size(); ++a) {
      const double lower = std::min(lower_[a], best_[a].value);  // the value is an upper bound of the minimum
      minima.push_back({best_[a].value, best_[a].w, std::isnan(lower) ? -kInfinity : lower});
    }
    return minima;
  }

 private:
  static bool NeedsDepth(const ConstraintAtom& atom) {
    return atom.kind == ConstraintKind::kImage || atom.kind == ConstraintKind::kDeadZone;
  }

  // The depth atom of an image or dead-zone atom's feature.
  int DepthAtomOf(int a) const {
    const auto it = std::find_if(atoms_.begin(), atoms_.end(), [&](const ConstraintAtom& atom) {
      return atom.kind == ConstraintKind::kDepth && atom.index == atoms_[a].index;
    });
    VSPLAN_CHECK(it != atoms_.end());
    return static_cast<int>(it - atoms_.begin());
  }

  // An atom found undefined somewhere (its feature behind the camera) has no
  // lower bound and is searched no further.
  void Abandon(int a) {
    undefined_[a] = true;
    lower_[a] = -kInfinity;
  }

  void SeedFromGrid() {
    std::vector<int> all(atoms_.size());
    for (size_t a = 0; a < atoms_.size(); ++a) all[a] = static_cast<int>(a);
    std::vector<double> values;
    for (int i = 0; i <= kGridIntervals; ++i) {
      const double w = static_cast<double>(i) / kGridIntervals;
      EvaluateAtomsAt(path_, scene_, atoms_, all, w, &values);
      for (size_t k = 0; k < all.size(); ++k) Offer(all[k], values[k], w);
    }
  }

  void Offer(int a, double value, double w) {
    if (NeedsDepth(atoms_[a]) && value == Undefined<double>(atoms_[a].reference)) undefined_[a] = true;
    if (value < best_[a].value) best_[a] = {value, w};
  }

  double Value(int a, double w) const {
    std::vector<double> value;
    EvaluateAtomsAt(path_, scene_, atoms_, {a}, w, &value);
    return value[0];
  }

  double Gap(int a) const { return CertificateGap(atoms_[a], best_[a].value); }

  // The proof loop described at the top.
  void Certify(int a) {
    if (method_ == MinimumProofMethod::kIntervalBranchAndBound) return SearchBoxes({a}, 0.0, 1.0);
    if (atoms_[a].kind == ConstraintKind::kDepth && !euler_norm_positive_) return SearchBoxes({a}, 0.0, 1.0);
    for (int restart = 0; restart < kMaxProofRestarts; ++restart) {
      const double level = best_[a].value - Gap(a);
      const std::optional<SurdPolynomial> f = polynomials_.AtLevel(atoms_[a], level);
      if (!f) {
        lower_[a] = 0.0;  // a distance: >= 0 >= level
        return;
      }
      const PositivityProof proof = ProveNonnegativeOnUnitInterval(*f);
      if (proof.outcome == PositivityProof::Outcome::kRefuted) {
        Offer(a, Value(a, proof.refuted_at), proof.refuted_at);
        RefineNear(a, proof.refuted_at);
        continue;
      }
      lower_[a] = level;
      for (const auto& [lo, hi] : proof.undecided) SearchBoxes({a}, lo, hi);
      return;
    }
    SearchBoxes({a}, 0.0, 1.0);
  }

  // Moves w to the nearby local minimum of atom a: downhill steps of growing
  // length until g' changes sign, then secant steps on g'.
  void RefineNear(int a, double w) {
    if (undefined_[a]) return;
    double slope = Slope(a, w);
    if (!std::isfinite(slope) || slope == 0.0) return;
    const double direction = slope < 0.0 ? 1.0 : -1.0;
    double step = 1.0 / (4 * kGridIntervals), previous = w;
    for (int i = 0; i < 8; ++i) {
      const double next = std::clamp(previous + direction * step, 0.0, 1.0);
      const double next_slope = Slope(a, next);
      if (!std::isfinite(next_slope)) return;
      if ((next_slope > 0.0) == (direction > 0.0) || next_slope == 0.0) {
        const double minimizer = direction > 0.0 ? SlopeZero(a, previous, next) : SlopeZero(a, next, previous);
        Offer(a, Value(a, minimizer), minimizer);
        return;
      }
      if (next == 0.0 || next == 1.0) {
        Offer(a, Value(a, next), next);
        return;
      }
      previous = next;
      step *= 2.0;
    }
  }

  // The zero of g' in [lo, hi] where g'(lo) < 0 <= g'(hi), by safeguarded
  // secant steps (regula falsi, Illinois variant); lo or hi when g' has no
  // sign change there.
  double SlopeZero(int a, double lo, double hi) const {
    double slope_lo = Slope(a, lo), slope_hi = Slope(a, hi);
    if (!(slope_lo < 0.0)) return lo;
    if (!(slope_hi > 0.0)) return hi;
    int side = 0;
    for (int step = 0; step < kMaxSecantSteps && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++step) {
      double w = (lo * slope_hi - hi * slope_lo) / (slope_hi - slope_lo);
      if (!(w > lo && w < hi)) w = 0.5 * (lo + hi);
      const double slope = Slope(a, w);
      if (!std::isfinite(slope)) break;
      if (slope == 0.0) return w;
      if (slope < 0.0) {
        lo = w, slope_lo = slope;
        if (side == -1) slope_hi *= 0.5;
        side = -1;
      } else {
        hi = w, slope_hi = slope;
        if (side == 1) slope_lo *= 0.5;
        side = 1;
      }
    }
    return 0.5 * (lo + hi);
  }

  double Slope(int a, double w) const {
    std::vector<Dual<double>> value;
    EvaluateAtomsAt(path_, scene_, atoms_, {a}, Dual<double>::Variable(w), &value);
    return value[0].derivative;
  }

  // ---------------------------------------------------------------------
  // Interval branch and bound of the atoms `open` on [lo, hi].

  void SearchBoxes(std::vector<int> open, double lo, double hi) {
    std::vector<Box> stack{Box{lo, hi, std::move(open)}};
    int boxes = 0;
    while (!stack.empty()) {
      Box box = std::move(stack.back());
      stack.pop_back();
      Examine(box, ++boxes >= kMaxBoxes, &stack);
    }
  }

  void Examine(const Box& box, bool out_of_budget, std::vector<Box>* stack) {
    std::vector<Dual2<Interval>> over_box;
    EvaluateAtomsAt(path_, scene_, atoms_, box.open, Dual2<Interval>::Variable(Interval(box.lo, box.hi)), &over_box);
    PointEvaluation<Interval> at_lo(path_, scene_, atoms_, box.open, box.lo);
    PointEvaluation<Interval> at_hi(path_, scene_, atoms_, box.open, box.hi);
    std::vector<size_t> unresolved;  // positions in box.open left by rules 1-4
    for (size_t k = 0; k < box.open.size(); ++k) {
      const int a = box.open[k];
      if (undefined_[a]) continue;
      if (const std::optional<double> bound = ClosingBound(a, box, over_box[k], at_lo, at_hi, k)) {
        lower_[a] = std::min(lower_[a], *bound);
      } else {
        unresolved.push_back(k);
      }
    }
    if (unresolved.empty()) return;
    const double mid = 0.5 * (box.lo + box.hi);
    PointEvaluation<Dual<Interval>> at_mid(path_, scene_, atoms_, box.open, mid);
    PointEvaluation<double> values(path_, scene_, atoms_, box.open, mid);
    const Interval x_minus_m = Interval(box.lo, box.hi) - Interval(mid);
    const bool final = out_of_budget || box.hi - box.lo <= kMinimumBoxWidth;
    std::vector<int> still_open;
    for (const size_t k : unresolved) {
      const int a = box.open[k];
      Offer(a, values[k], mid);
      if (undefined_[a]) continue;
      const Dual2<Interval>& g = over_box[k];
      const double bound = std::max({g.value.lo(), MeanValueBound(g, at_mid[k], x_minus_m),
                                     SecondOrderBound(g, at_mid[k], x_minus_m)});  // rule 5
      if (final || bound >= best_[a].value - Gap(a)) {
        lower_[a] = std::min(lower_[a], bound);
      } else {
        still_open.push_back(a);
      }
    }
    if (still_open.empty()) return;
    stack->push_back(Box{mid, box.hi, still_open});
    stack->push_back(Box{box.lo, mid, std::move(still_open)});
  }

  // Rules 1-4 for atom a (the k-th open atom of the box); nullopt if none applies.
  std::optional<double> ClosingBound(int a, const Box& box, const Dual2<Interval>& g, PointEvaluation<Interval>& at_lo,
                                     PointEvaluation<Interval>& at_hi, size_t k) {
    if (g.value.lo() >= best_[a].value - Gap(a)) return g.value.lo();
    if (g.first.lo() >= 0.0) return std::max(g.value.lo(), at_lo[k].lo());
    if (g.first.hi() <= 0.0) return std::max(g.value.lo(), at_hi[k].lo());
    if (g.second.hi() <= 0.0) return std::max(g.value.lo(), std::min(at_lo[k].lo(), at_hi[k].lo()));
    if (g.second.lo() >= 0.0) return std::max(g.value.lo(), ConvexBound(a, box));
    return std::nullopt;
  }

  // Rule 4: g convex on the box, so the tangent at any p of the box lies
  // below g there; p is the minimizer of g on the box.
  double ConvexBound(int a, const Box& box) {
    const double p = SlopeZero(a, box.lo, box.hi);
    std::vector<Dual<Interval>> at_p;
    EvaluateAtomsAt(path_, scene_, atoms_, {a}, AtPoint<Dual<Interval>>(p), &at_p);
    Offer(a, Value(a, p), p);
    return (at_p[0].value + at_p[0].derivative * (Interval(box.lo, box.hi) - Interval(p))).lo();
  }

  const CameraPath& path_;
  const PlanningScene& scene_;
  const std::vector<ConstraintAtom>& atoms_;
  const MinimumProofMethod method_;
  AtomPolynomials polynomials_;
  std::vector<Best> best_;
  std::vector<double> lower_;
  std::vector<bool> undefined_;
  bool euler_norm_positive_ = false;
};

}  // namespace

std::vector<AtomMinimum> AtomMinima(const CameraPath& path, const PlanningScene& scene,
                                    const std::vector<ConstraintAtom>& atoms, MinimumProofMethod method) {
  return AtomMinimumSearch(path, scene, atoms, method).Run();
}

}  // namespace vsplan
