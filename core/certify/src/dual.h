#pragma once
// Forward-mode automatic differentiation in one variable over a scalar type T
// (double or Interval, interval.h): evaluating an expression on Dual<T> gives
// its value and its exact first derivative, on Dual2<T> also the second, by
// the chain rule applied operation by operation (Griewank & Walther,
// "Evaluating Derivatives", 2nd ed., SIAM 2008, ch. 3 and 13; the Jet of
// Ceres Solver's jet.h, for one variable).
//
// Over T = Interval, an expression evaluated at a seed (X, 1[, 0]) encloses
// the function's values over X and its derivatives over X: the inclusion of
// interval arithmetic carries through every rule below, which is what the
// certificate's enclosures use (atom_minima.cc).

#include "interval.h"

namespace vsplan {

template <class T>
struct Dual {
  T value;
  T derivative;

  Dual(double constant = 0.0) : value(constant), derivative(0.0) {}  // NOLINT: implicit, like a number
  Dual(T v, T d) : value(v), derivative(d) {}
  // The independent variable at x: derivative 1.
  static Dual Variable(const T& x) { return Dual(x, T(1.0)); }

  Dual operator-() const { return {-value, -derivative}; }
  friend Dual operator+(const Dual& a, const Dual& b) { return {a.value + b.value, a.derivative + b.derivative}; }
  friend Dual operator-(const Dual& a, const Dual& b) { return {a.value - b.value, a.derivative - b.derivative}; }
  friend Dual operator*(const Dual& a, const Dual& b) {
    return {a.value * b.value, a.derivative * b.value + a.value * b.derivative};
  }
  // (a / b)' = (a' - (a / b) b') / b.
  friend Dual operator/(const Dual& a, const Dual& b) {
    const T q = a.value / b.value;
    return {q, (a.derivative - q * b.derivative) / b.value};
  }
};

template <class T>
Dual<T> Square(const Dual<T>& a) {
  return {Square(a.value), T(2.0) * a.value * a.derivative};
}

// (sqrt a)' = a' / (2 sqrt a): unbounded (over intervals, the whole line)
// where a may vanish.
template <class T>
Dual<T> Sqrt(const Dual<T>& a) {
  const T root = Sqrt(a.value);
  return {root, a.derivative / (T(2.0) * root)};
}

template <class T>
bool CertainlyPositive(const Dual<T>& a) {
  return CertainlyPositive(a.value);
}

// Value, first and second derivative.
template <class T>
struct Dual2 {
  T value;
  T first;
  T second;

  Dual2(double constant = 0.0) : value(constant), first(0.0), second(0.0) {}  // NOLINT: implicit, like a number
  Dual2(T v, T d, T dd) : value(v), first(d), second(dd) {}
  static Dual2 Variable(const T& x) { return Dual2(x, T(1.0), T(0.0)); }

  Dual2 operator-() const { return {-value, -first, -second}; }
  friend Dual2 operator+(const Dual2& a, const Dual2& b) {
    return {a.value + b.value, a.first + b.first, a.second + b.second};
  }
  friend Dual2 operator-(const Dual2& a, const Dual2& b) {
    return {a.value - b.value, a.first - b.first, a.second - b.second};
  }
  // (ab)'' = a'' b + 2 a' b' + a b''.
  friend Dual2 operator*(const Dual2& a, const Dual2& b) {
    return {a.value * b.value, a.first * b.value + a.value * b.first,
            a.second * b.value + T(2.0) * a.first * b.first + a.value * b.second};
  }
  // q = a / b: q' = (a' - q b') / b, q'' = (a'' - 2 q' b' - q b'') / b.
  friend Dual2 operator/(const Dual2& a, const Dual2& b) {
    const T q = a.value / b.value;
    const T dq = (a.first - q * b.first) / b.value;
    return {q, dq, (a.second - T(2.0) * dq * b.first - q * b.second) / b.value};
  }
};

// (a^2)'' = 2 (a'^2 + a a'').
template <class T>
Dual2<T> Square(const Dual2<T>& a) {
  return {Square(a.value), T(2.0) * a.value * a.first, T(2.0) * (Square(a.first) + a.value * a.second)};
}

// s = sqrt a: s' = a' / (2 s), s'' = (a'' - 2 s'^2) / (2 s).
template <class T>
Dual2<T> Sqrt(const Dual2<T>& a) {
  const T root = Sqrt(a.value);
  const T first = a.first / (T(2.0) * root);
  return {root, first, (a.second - T(2.0) * Square(first)) / (T(2.0) * root)};
}

template <class T>
bool CertainlyPositive(const Dual2<T>& a) {
  return CertainlyPositive(a.value);
}

}  // namespace vsplan
