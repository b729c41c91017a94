#include "interval_minimum.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "vsplan/core/base/result.h"
#include "vsplan/core/path/polynomial.h"

namespace vsplan {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// 2u = 2^-52: fl(a - b) differs from a - b by at most u |a - b| <= 2u |fl(a - b)|.
constexpr double kTwoUnitRoundoff = std::numeric_limits<double>::epsilon();
// Safeguarded Newton converges in < 60 steps (bisection alone halves a
// bracket of width 1 to 2^-50 in 50); the cap only guards against cycling.
constexpr int kMaxRefinementSteps = 200;

double RoundDown(double x) { return std::nextafter(x, -kInfinity); }
double RoundUp(double x) { return std::nextafter(x, kInfinity); }

// Pascal's triangle up to kMaxCertifiedDegree: exact integers in double.
using BinomialTable = std::array<std::array<double, kMaxCertifiedDegree + 1>, kMaxCertifiedDegree + 1>;

const BinomialTable& Binomials() {
  static const BinomialTable table = [] {
    BinomialTable c{};
    for (int n = 0; n <= kMaxCertifiedDegree; ++n) {
      c[n][0] = c[n][n] = 1.0;
      for (int k = 1; k < n; ++k) c[n][k] = c[n - 1][k - 1] + c[n - 1][k];
    }
    return c;
  }();
  return table;
}

// +1 or -1 when x, known to within bound, certainly has that sign; else 0.
int CertainSign(double x, double bound) { return x > bound ? 1 : (x < -bound ? -1 : 0); }

// (1 + 4 eps) >= 1 / (1 - u)^3: inflates a sum of three nonnegative rounded
// terms to a rigorous upper bound of their exact sum.
constexpr double kInflate = 1.0 + 4.0 * kTwoUnitRoundoff;

// The Bernstein form of p on [lo, hi] with the summaries the searches use.
struct Box {
  double lo = 0.0;
  double hi = 1.0;
  BernsteinForm form;
  double lower = 0.0;      // min_i (b_i - e_i) rounded down: p >= lower on the box
  double spread = 0.0;     // max_i b_i - min_i b_i
  double max_error = 0.0;  // max_i e_i
};

Box MakeBox(double lo, double hi, BernsteinForm form) {
  const std::vector<double>& b = form.coefficients;
  const std::vector<double>& e = form.error_bounds;
  double lower = kInfinity;
  for (size_t i = 0; i < b.size(); ++i) lower = std::min(lower, b[i] - e[i]);
  const auto [min_b, max_b] = std::minmax_element(b.begin(), b.end());
  const double spread = *max_b - *min_b;
  const double max_error = *std::max_element(e.begin(), e.end());
  // The smallest rounded difference, moved down one ulp, lies below every
  // exact difference.
  return Box{lo, hi, std::move(form), RoundDown(lower), spread, max_error};
}

std::pair<Box, Box> Split(const Box& box) {
  const double mid = 0.5 * (box.lo + box.hi);
  auto [left, right] = SplitAtMidpoint(box.form);
  return {MakeBox(box.lo, mid, std::move(left)), MakeBox(mid, box.hi, std::move(right))};
}

// The certain signs of b_{i+1} - b_i, proportional to p' on the box.
std::vector<int> DerivativeSigns(const BernsteinForm& form) {
  const std::vector<double>& b = form.coefficients;
  const std::vector<double>& e = form.error_bounds;
  std::vector<int> signs(b.size() - 1);
  for (size_t i = 0; i + 1 < b.size(); ++i) {
    const double d = b[i + 1] - b[i];
    signs[i] = CertainSign(d, (e[i] + e[i + 1] + kTwoUnitRoundoff * std::abs(d)) * kInflate);
  }
  return signs;
}

std::vector<int> CoefficientSigns(const BernsteinForm& form) {
  std::vector<int> signs(form.coefficients.size());
  for (size_t i = 0; i < signs.size(); ++i) signs[i] = CertainSign(form.coefficients[i], form.error_bounds[i]);
  return signs;
}

bool AllEqual(const std::vector<int>& signs, int sign) {
  return std::all_of(signs.begin(), signs.end(), [sign](int s) { return s == sign; });
}

// True when every assignment of signs to the uncertain coefficients gives
// exactly one sign change: certain ends of opposite signs, and the uncertain
// coefficients only between the last of the first sign and the first of the
// second.
bool CertainlyOneSignChange(const std::vector<int>& signs) {
  const int first = signs.front();
  if (first == 0 || signs.back() != -first) return false;
  size_t i = 0;
  while (signs[i] == first) ++i;
  while (signs[i] == 0) ++i;
  for (; i < signs.size(); ++i) {
    if (signs[i] != -first) return false;
  }
  return true;
}

// A sign change of f in [lo, hi], where f has sign sign_at_lo at lo and the
// opposite at hi: Newton on f, safeguarded by bisection of the bracket
// (Numerical Recipes' rtsafe). evaluate(x) returns f(x) with its rounding
// bound; the search stops when the bracket is narrower than kMinimumBoxWidth
// or f(x) is within that bound, so that its sign carries no information.
template <class Evaluate>
double RefineSignChange(Evaluate evaluate, const Polynomial& df, double lo, double hi, int sign_at_lo) {
  double x = 0.5 * (lo + hi);
  double previous_step = hi - lo;
  for (int step = 0; step < kMaxRefinementSteps && hi - lo > kMinimumBoxWidth; ++step) {
    const PolynomialValue f = evaluate(x);
    if (std::abs(f.value) <= f.error_bound) return x;
    ((f.value > 0.0 ? 1 : -1) == sign_at_lo ? lo : hi) = x;
    const double slope = df.Evaluate(x);
    const double newton = x - f.value / slope;
    const bool newton_ok = std::isfinite(newton) && newton > lo && newton < hi &&
                           std::abs(2.0 * f.value) <= std::abs(previous_step * slope);
    const double next = newton_ok ? newton : 0.5 * (lo + hi);
    previous_step = next - x;
    if (next == x) return x;
    x = next;
  }
  return x;
}

// Horner without a bound, for derivatives (whose coefficients k a_k already
// round, so compensated evaluation would not help): Horner's bound is a worst
// case far above the actual rounding, and stopping on it would leave critical
// points unrefined; the bracket width and Newton's stagnation stop instead.
auto SlopeEvaluator(const Polynomial& f) {
  return [&f](double x) { return PolynomialValue{f.Evaluate(x), 0.0}; };
}

auto AccurateEvaluator(const Polynomial& f) {
  return [&f](double x) { return f.EvaluateAccurately(x); };
}

struct Incumbent {
  double value = kInfinity;
  double w = 0.0;
};

// The state of one branch and bound (see MinimumOnUnitInterval).
class MinimumSearch {
 public:
  explicit MinimumSearch(const Polynomial& p)
      : p_(p), dp_(p.Derivative()), ddp_(dp_.Derivative()), max_abs_coefficient_(p.MaxAbsCoefficient()) {}

  IntervalMinimum Run() {
    Offer(0.0);
    Offer(1.0);
    Push(MakeBox(0.0, 1.0, ToBernsteinOnUnitInterval(p_)));
    while (!heap_.empty()) Examine(Pop());
    const double lower_bound = std::min(lower_bound_, best_.value);
    const double upper_bound = RoundUp(best_.value + best_error_bound_);
    return IntervalMinimum{best_.value, best_.w, lower_bound, upper_bound, box_count_};
  }

 private:
  void Examine(Box box) {
    ++box_count_;
    if (box.lower >= ImprovementThreshold() || box_count_ >= kMaxMinimumBoxes) return Close(box);
    TryCriticalPoint(box);
    if (box.spread <= 2.0 * box.max_error) return CloseFlat(box);
    const std::vector<int> slope_signs = DerivativeSigns(box.form);
    if (AllEqual(slope_signs, 1) || AllEqual(slope_signs, -1)) return Close(box);
    if (box.hi - box.lo <= kMinimumBoxWidth) return Close(box);
    auto [left, right] = Split(box);
    Offer(left.hi);
    Push(std::move(left));
    Push(std::move(right));
  }

  // Improvements smaller than the slack plus the (compensated, ~u |value|)
  // rounding of the best value are not sought: a box whose lower bound is
  // above this is closed.
  double ImprovementThreshold() const {
    const double slack = kMinimumValueTolerance * (1.0 + std::min(std::abs(best_.value), max_abs_coefficient_));
    return best_.value - (slack + best_error_bound_);
  }

  // Offers the local minimum between the box's ends when p' (as evaluated:
  // this only improves the incumbent) goes from negative to positive there.
  void TryCriticalPoint(const Box& box) {
    if (!(dp_.Evaluate(box.lo) < 0.0 && dp_.Evaluate(box.hi) > 0.0) || HoldsCriticalPoint(box)) return;
    critical_points_.push_back(RefineSignChange(SlopeEvaluator(dp_), ddp_, box.lo, box.hi, -1));
    Offer(critical_points_.back());
  }

  // p varies on the box by less than its coefficients' rounding bounds, which
  // subdivision would not reduce: its midpoint stands for it, and the box
  // adds at most its spread plus twice its bound to the gap.
  void CloseFlat(const Box& box) {
    Offer(0.5 * (box.lo + box.hi));
    Close(box);
  }

  bool HoldsCriticalPoint(const Box& box) const {
    return std::any_of(critical_points_.begin(), critical_points_.end(),
                       [&box](double w) { return w >= box.lo && w <= box.hi; });
  }

  void Close(const Box& box) { lower_bound_ = std::min(lower_bound_, box.lower); }

  void Offer(double w) {
    const PolynomialValue value = p_.EvaluateAccurately(w);
    if (value.value >= best_.value) return;
    best_ = Incumbent{value.value, w};
    best_error_bound_ = value.error_bound;
  }

  // A binary heap on the lower bound: the most promising box first.
  static bool Later(const Box& a, const Box& b) { return a.lower > b.lower; }
  void Push(Box box) {
    heap_.push_back(std::move(box));
    std::push_heap(heap_.begin(), heap_.end(), Later);
  }
  Box Pop() {
    std::pop_heap(heap_.begin(), heap_.end(), Later);
    Box box = std::move(heap_.back());
    heap_.pop_back();
    return box;
  }

  const Polynomial& p_;
  const Polynomial dp_;
  const Polynomial ddp_;
  const double max_abs_coefficient_;
  Incumbent best_;
  double best_error_bound_ = 0.0;
  double lower_bound_ = kInfinity;
  int box_count_ = 0;
  std::vector<double> critical_points_;
  std::vector<Box> heap_;
};

// b_i and its bound as stated at ToBernsteinOnUnitInterval. The bound's terms:
// u |b_i| / (1 - u) for the final sum; gamma_{3i+3} times the magnitudes of
// the 3 (i + 1) correction terms (each <= u (i + 2) |a_k| h_k); u^2 |a_k| h_k
// each for the rounding of a_k l_k and for the truncation of h + l.
PolynomialValue BernsteinCoefficient(const Polynomial& p, int i) {
  const int n = p.Degree();
  const BinomialTable& c = Binomials();
  double sum = 0.0;
  double correction = 0.0;
  double magnitude = 0.0;  // sum_k |a_k| h_k
  for (int k = 0; k <= i; ++k) {
    const double a = p.Coefficient(k);
    const double h = c[i][k] / c[n][k];
    const double l = std::fma(-h, c[n][k], c[i][k]) / c[n][k];
    const double product = a * h;
    const double product_error = std::fma(a, h, -product);  // exact
    const double next = sum + product;
    const double z = next - sum;
    const double sum_error = (sum - (next - z)) + (product - z);  // Knuth's two-sum: exact
    sum = next;
    correction += product_error + sum_error + a * l;
    magnitude += std::abs(a) * h;
  }
  const double value = sum + correction;
  if (i == 0) return PolynomialValue{value, 0.0};  // b_0 = a_0, exactly
  // The factor 2 on each term covers 1 / (1 - u), the rounding of
  // `magnitude` (gamma_{2i+2}) and that of this line.
  const double u = 0.5 * kTwoUnitRoundoff;
  const double bound = 2.0 * u * std::abs(value) + 2.0 * u * magnitude * (RoundingGamma(3 * i + 3) * (i + 4) + 2.0 * u);
  return PolynomialValue{value, RoundUp(bound)};
}

// A point of the cluster [lo, hi] where p vanishes up to rounding: a sign
// change of p if its ends certainly differ in sign, else one of p', else the
// middle; an end of the cluster instead when p is smaller there.
double LocateInCluster(const Polynomial& p, const Polynomial& dp, double lo, double hi) {
  const auto sign_of = [](const PolynomialValue& f) { return CertainSign(f.value, f.error_bound); };
  const int p_lo = sign_of(p.EvaluateAccurately(lo));
  const int p_hi = sign_of(p.EvaluateAccurately(hi));
  const int dp_lo = sign_of(PolynomialValue{dp.Evaluate(lo), dp.EvaluationErrorBound(lo)});
  const int dp_hi = sign_of(PolynomialValue{dp.Evaluate(hi), dp.EvaluationErrorBound(hi)});
  double x = 0.5 * (lo + hi);
  if (p_lo * p_hi == -1) {
    x = RefineSignChange(AccurateEvaluator(p), dp, lo, hi, p_lo);
  } else if (dp_lo * dp_hi == -1) {
    const Polynomial ddp = dp.Derivative();
    x = RefineSignChange(SlopeEvaluator(dp), ddp, lo, hi, dp_lo);
  }
  for (const double end : {lo, hi}) {
    if (std::abs(p.EvaluateAccurately(end).value) < std::abs(p.EvaluateAccurately(x).value)) x = end;
  }
  return x;
}

// Appends [lo, hi] to the clusters, merging it with the last when adjacent.
void AddToClusters(double lo, double hi, std::vector<std::pair<double, double>>& clusters) {
  if (!clusters.empty() && clusters.back().second == lo) {
    clusters.back().second = hi;
  } else {
    clusters.emplace_back(lo, hi);
  }
}

}  // namespace

double Binomial(int n, int k) {
  VSPLAN_CHECK(0 <= k && k <= n && n <= kMaxCertifiedDegree);
  return Binomials()[n][k];
}

BernsteinForm ToBernsteinOnUnitInterval(const Polynomial& p) {
  const int n = p.Degree();
  VSPLAN_CHECK(n <= kMaxCertifiedDegree);
  BernsteinForm form;
  for (int i = 0; i <= n; ++i) {
    const PolynomialValue b = BernsteinCoefficient(p, i);
    form.coefficients.push_back(b.value);
    form.error_bounds.push_back(b.error_bound);
  }
  return form;
}

std::pair<BernsteinForm, BernsteinForm> SplitAtMidpoint(const BernsteinForm& form) {
  const size_t n = form.coefficients.size() - 1;
  VSPLAN_CHECK(form.error_bounds.size() == n + 1);
  BernsteinForm left{std::vector<double>(n + 1), std::vector<double>(n + 1)};
  BernsteinForm right{std::vector<double>(n + 1), std::vector<double>(n + 1)};
  std::vector<double> b = form.coefficients;
  std::vector<double> e = form.error_bounds;
  left.coefficients[0] = b[0];
  left.error_bounds[0] = e[0];
  right.coefficients[n] = b[n];
  right.error_bounds[n] = e[n];
  for (size_t level = 1; level <= n; ++level) {
    for (size_t i = 0; i + level <= n; ++i) {
      b[i] = 0.5 * (b[i] + b[i + 1]);
      e[i] = (0.5 * (e[i] + e[i + 1]) + kTwoUnitRoundoff * std::abs(b[i])) * kInflate;
    }
    left.coefficients[level] = b[0];
    left.error_bounds[level] = e[0];
    right.coefficients[n - level] = b[n - level];
    right.error_bounds[n - level] = e[n - level];
  }
  return {std::move(left), std::move(right)};
}

IntervalMinimum MinimumOnUnitInterval(const Polynomial& p) {
  VSPLAN_CHECK(p.IsFinite() && p.Degree() <= kMaxCertifiedDegree);
  if (p.Degree() == 0) {
    const double a0 = p.Coefficient(0);
    return IntervalMinimum{a0, 0.0, a0, a0, 1};
  }
  return MinimumSearch(p).Run();
}

std::vector<double> RealRootsOnUnitInterval(const Polynomial& p) {
  VSPLAN_CHECK(p.IsFinite() && p.Degree() <= kMaxCertifiedDegree);
  if (p.Degree() == 0) return {};
  const Polynomial dp = p.Derivative();
  std::vector<double> roots;
  std::vector<std::pair<double, double>> clusters;
  // Depth first, left child on top, so boxes leave the stack in increasing w.
  std::vector<Box> stack{MakeBox(0.0, 1.0, ToBernsteinOnUnitInterval(p))};
  while (!stack.empty()) {
    const Box box = std::move(stack.back());
    stack.pop_back();
    const std::vector<int> signs = CoefficientSigns(box.form);
    if (AllEqual(signs, 1) || AllEqual(signs, -1)) continue;
    if (AllEqual(signs, 0) || box.hi - box.lo <= kMinimumBoxWidth) {
      AddToClusters(box.lo, box.hi, clusters);
    } else if (CertainlyOneSignChange(signs)) {
      roots.push_back(RefineSignChange(AccurateEvaluator(p), dp, box.lo, box.hi, signs.front()));
    } else {
      auto [left, right] = Split(box);
      stack.push_back(std::move(right));
      stack.push_back(std::move(left));
    }
  }
  for (const auto& [lo, hi] : clusters) roots.push_back(LocateInCluster(p, dp, lo, hi));
  std::sort(roots.begin(), roots.end());
  return roots;
}

RatioMinimum MinimumOfRatio(const Polynomial& numerator, const Polynomial& denominator) {
  const auto ratio = [&](double w) { return numerator.Evaluate(w) / denominator.Evaluate(w); };
  RatioMinimum best{ratio(0.0), 0.0};
  const auto offer = [&](double w) {
    const double value = ratio(w);
    if (value < best.value) best = {value, w};
  };
  offer(1.0);
  const Polynomial critical = numerator.Derivative() * denominator - numerator * denominator.Derivative();
  if (critical.IsZero()) return best;  // the ratio is constant
  for (double w : RealRootsOnUnitInterval(critical)) offer(w);
  return best;
}

}  // namespace vsplan
