#pragma once
// Closed real intervals [lo, hi] in double with outward rounding, the
// arithmetic of the certificate's enclosures (Moore, Kearfott & Cloud,
// "Introduction to Interval Analysis", SIAM 2009, ch. 2–6).
//
// Inclusion: for every operation op and all reals x in a, y in b,
// x op y lies in a op b. An expression evaluated on intervals therefore
// encloses the range of the same expression over its arguments, whatever the
// rounding: this is the guarantee the certificate rests on.
//
// Rounding model. Each bound x is computed in round-to-nearest, which errs by
// at most half the spacing of the doubles next to x: at most |x| 2^-53 for a
// normal x, at most 2^-1075 below. It is then moved outward by
// e = |x| 2^-52 + 2^-1000 (Down(x) = x - e, Up(x) = x + e, each rounded to
// nearest): for |x| >= 2^-969, |x| 2^-52 is exact and at least one spacing of
// x, so the rounded x - e lies at least one spacing below x, beyond the exact
// value; below that, 2^-1000 dwarfs every spacing in reach. (Two additions
// instead of std::nextafter, a library call that made the certificate 3x
// slower.) This needs IEEE double arithmetic in round-to-nearest without
// excess precision or FMA contraction (x86-64 SSE2, -std=c++20, as
// polynomial.h). Overflow gives infinite bounds; a NaN bound (inf - inf) is
// replaced by the infinite one, and a NaN product (0 * inf, where a bound is
// unbounded) is skipped: the other products bound the range. So an operation
// never loses inclusion, it only widens; interval_test.cc checks the rounding
// against error-free transformations.

#include <algorithm>
#include <cmath>
#include <limits>

namespace vsplan {

class Interval {
 public:
  // The point interval [x, x] (exact).
  constexpr Interval(double x = 0.0) : lo_(x), hi_(x) {}  // NOLINT: implicit by design, like a number
  // [lo, hi]; precondition lo <= hi (not checked: the hot path).
  constexpr Interval(double lo, double hi) : lo_(lo), hi_(hi) {}
  static Interval Entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double width() const { return hi_ - lo_; }
  bool CertainlyPositive() const { return lo_ > 0.0; }
  bool Contains(double x) const { return lo_ <= x && x <= hi_; }

  Interval operator-() const { return {-hi_, -lo_}; }
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }

  friend Interval operator+(const Interval& a, const Interval& b) { return Outward(a.lo_ + b.lo_, a.hi_ + b.hi_); }
  friend Interval operator-(const Interval& a, const Interval& b) { return Outward(a.lo_ - b.hi_, a.hi_ - b.lo_); }
  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p1 = a.lo_ * b.lo_, p2 = a.lo_ * b.hi_, p3 = a.hi_ * b.lo_, p4 = a.hi_ * b.hi_;
    return Outward(Min4(p1, p2, p3, p4), Max4(p1, p2, p3, p4));
  }
  // The whole line when b may contain 0.
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (!(b.lo_ > 0.0 || b.hi_ < 0.0)) return Entire();
    const double q1 = a.lo_ / b.lo_, q2 = a.lo_ / b.hi_, q3 = a.hi_ / b.lo_, q4 = a.hi_ / b.hi_;
    return Outward(Min4(q1, q2, q3, q4), Max4(q1, q2, q3, q4));
  }

 private:
  // Min and max that skip a NaN operand.
  static double Lesser(double a, double b) { return (b < a || a != a) ? b : a; }
  static double Greater(double a, double b) { return (b > a || a != a) ? b : a; }
  static double Min4(double a, double b, double c, double d) { return Lesser(Lesser(a, b), Lesser(c, d)); }
  static double Max4(double a, double b, double c, double d) { return Greater(Greater(a, b), Greater(c, d)); }
  static double Widening(double x) { return std::abs(x) * 0x1p-52 + 0x1p-1000; }
  static Interval Outward(double lo, double hi) {
    constexpr double kInfinity = std::numeric_limits<double>::infinity();
    const double down = lo - Widening(lo), up = hi + Widening(hi);
    return {down == down ? down : -kInfinity, up == up ? up : kInfinity};
  }
  friend Interval Square(const Interval& a);
  friend Interval Sqrt(const Interval& a);

  double lo_;
  double hi_;
};

// {x^2 : x in a}: tighter than a * a when a contains 0.
inline Interval Square(const Interval& a) {
  const double l = a.lo_ * a.lo_, h = a.hi_ * a.hi_;
  const Interval r = a.lo_ >= 0.0   ? Interval::Outward(l, h)
                     : a.hi_ <= 0.0 ? Interval::Outward(h, l)
                                    : Interval::Outward(0.0, l > h ? l : h);
  return {r.lo_ > 0.0 ? r.lo_ : 0.0, r.hi_};
}

// {sqrt(x) : x in a, x >= 0}. Precondition: the exact quantity a encloses is
// >= 0 (a sum of squares), so the negative part of a, if any, is rounding.
inline Interval Sqrt(const Interval& a) {
  const Interval r = Interval::Outward(std::sqrt(a.lo_ > 0.0 ? a.lo_ : 0.0), std::sqrt(a.hi_ > 0.0 ? a.hi_ : 0.0));
  return {r.lo_ > 0.0 ? r.lo_ : 0.0, r.hi_};
}

// Arithmetic on plain doubles under the same names, so that one template
// evaluates an expression in double (a value) or in Interval (an enclosure).
inline double Square(double x) { return x * x; }
inline double Sqrt(double x) { return std::sqrt(x); }
inline bool CertainlyPositive(double x) { return x > 0.0; }
inline bool CertainlyPositive(const Interval& x) { return x.CertainlyPositive(); }

}  // namespace vsplan
