#pragma once
/// \file jet.hpp
/// Second-order Taylor jets for exact time derivatives of explicit formulas.
///
/// A `Jet2<T>` carries a value and its first and second derivative with respect to one
/// parameter (time, in loopdyn): x(t) = v + d1 t + d2 t^2 / 2 + O(t^3). Arithmetic and the
/// elementary functions propagate the three coefficients exactly (forward-mode automatic
/// differentiation), so evaluating the explicit loop solution on jets built from
/// (q1, qd1, qdd1) yields (q2, qd2, qdd2) without finite differences and independently of the
/// implicit Jacobians.

#include <cmath>

namespace loopdyn {

template <class T>
struct Jet2 {
  T v{};   ///< value
  T d1{};  ///< first derivative
  T d2{};  ///< second derivative

  Jet2() = default;
  Jet2(T value) : v(value), d1(0), d2(0) {}  // NOLINT: implicit promotion of constants
  Jet2(T value, T first, T second) : v(value), d1(first), d2(second) {}

  Jet2& operator+=(const Jet2& o) {
    v += o.v;
    d1 += o.d1;
    d2 += o.d2;
    return *this;
  }
  Jet2& operator-=(const Jet2& o) {
    v -= o.v;
    d1 -= o.d1;
    d2 -= o.d2;
    return *this;
  }
  Jet2& operator*=(const Jet2& o) {
    *this = *this * o;
    return *this;
  }
  Jet2& operator/=(const Jet2& o) {
    *this = *this / o;
    return *this;
  }

  friend Jet2 operator+(Jet2 a, const Jet2& b) { return a += b; }
  friend Jet2 operator-(Jet2 a, const Jet2& b) { return a -= b; }
  friend Jet2 operator-(const Jet2& a) { return {-a.v, -a.d1, -a.d2}; }
  friend Jet2 operator*(const Jet2& a, const Jet2& b) {
    return {a.v * b.v, a.d1 * b.v + a.v * b.d1, a.d2 * b.v + T(2) * a.d1 * b.d1 + a.v * b.d2};
  }
  friend Jet2 operator/(const Jet2& a, const Jet2& b) {
    // r = a / b  =>  a = r b  =>  r' = (a' - r b') / b,  r'' = (a'' - 2 r' b' - r b'') / b
    const T r = a.v / b.v;
    const T r1 = (a.d1 - r * b.d1) / b.v;
    const T r2 = (a.d2 - T(2) * r1 * b.d1 - r * b.d2) / b.v;
    return {r, r1, r2};
  }
};

template <class T>
Jet2<T> sin(const Jet2<T>& x) {
  using std::cos;
  using std::sin;
  const T s = sin(x.v), c = cos(x.v);
  return {s, c * x.d1, c * x.d2 - s * x.d1 * x.d1};
}
template <class T>
Jet2<T> cos(const Jet2<T>& x) {
  using std::cos;
  using std::sin;
  const T s = sin(x.v), c = cos(x.v);
  return {c, -s * x.d1, -s * x.d2 - c * x.d1 * x.d1};
}
template <class T>
Jet2<T> sqrt(const Jet2<T>& x) {
  using std::sqrt;
  const T r = sqrt(x.v);
  // r' = x' / (2 r),  r'' = (x'' - 2 r'^2) / (2 r)
  const T r1 = x.d1 / (T(2) * r);
  return {r, r1, (x.d2 - T(2) * r1 * r1) / (T(2) * r)};
}
/// atan2(y, x) with derivative (x y' - y x') / (x^2 + y^2).
template <class T>
Jet2<T> atan2(const Jet2<T>& y, const Jet2<T>& x) {
  using std::atan2;
  const Jet2<T> num = x * Jet2<T>(0, y.d1, y.d2) - y * Jet2<T>(0, x.d1, x.d2);
  const Jet2<T> den = x * x + y * y;
  // d/dt atan2 = (x y' - y x') / (x^2 + y^2); build the jet of the angle from it.
  const Jet2<T> rate = Jet2<T>(num.d1, num.d2, 0) / den;  // value = first derivative
  return {atan2(y.v, x.v), rate.v, rate.d1};
}

/// Value of a scalar, for double and jets alike (used by diagnostics only).
inline double value_of(double x) { return x; }
template <class T>
double value_of(const Jet2<T>& x) {
  return value_of(x.v);
}

}  // namespace loopdyn
