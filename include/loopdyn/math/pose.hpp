#pragma once
/// \file pose.hpp
/// Small fixed-size 3-vectors, 3x3 matrices and rigid transforms over any scalar type.
///
/// The kinematics is written once over a scalar `S` (double, `Jet2<double>`, and later the
/// symbolic type), so these types use only +, -, *, / and the free functions sin, cos, sqrt.
/// Convention: `Pose{R, p}` maps coordinates in the child frame to the parent frame,
/// x_parent = R x_child + p (a homogeneous matrix [R p; 0 1]).

#include <array>

namespace loopdyn {

template <class S>
struct Vec3 {
  S x{}, y{}, z{};
  const S& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  S& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  friend Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend Vec3 operator-(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
  friend Vec3 operator*(const S& k, const Vec3& a) { return {k * a.x, k * a.y, k * a.z}; }
};

template <class S>
S dot(const Vec3<S>& a, const Vec3<S>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class S>
Vec3<S> cross(const Vec3<S>& a, const Vec3<S>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

template <class S>
struct Mat3 {
  std::array<std::array<S, 3>, 3> m{};
  static Mat3 identity() {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = S(i == j ? 1 : 0);
    return r;
  }
  const S& operator()(int i, int j) const { return m[i][j]; }
  S& operator()(int i, int j) { return m[i][j]; }
  Vec3<S> col(int j) const { return {m[0][j], m[1][j], m[2][j]}; }
  Mat3 transpose() const {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = m[j][i];
    return r;
  }
  friend Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
  }
  friend Vec3<S> operator*(const Mat3& a, const Vec3<S>& v) {
    return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z, a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
            a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
  }
};

/// Rotation about z by the angle with cosine c and sine s.
template <class S>
Mat3<S> rot_z(const S& c, const S& s) {
  Mat3<S> r = Mat3<S>::identity();
  r.m[0][0] = c;
  r.m[0][1] = -s;
  r.m[1][0] = s;
  r.m[1][1] = c;
  return r;
}
/// Rotation about x by the angle with cosine c and sine s.
template <class S>
Mat3<S> rot_x(const S& c, const S& s) {
  Mat3<S> r = Mat3<S>::identity();
  r.m[1][1] = c;
  r.m[1][2] = -s;
  r.m[2][1] = s;
  r.m[2][2] = c;
  return r;
}

template <class S>
struct Pose {
  Mat3<S> R = Mat3<S>::identity();
  Vec3<S> p{S(0), S(0), S(0)};

  static Pose identity() { return Pose{}; }
  /// Compose: (this * o) maps o's child coordinates to this pose's parent.
  friend Pose operator*(const Pose& a, const Pose& b) { return {a.R * b.R, a.R * b.p + a.p}; }
  Vec3<S> apply(const Vec3<S>& v) const { return R * v + p; }
  Pose inverse() const {
    Mat3<S> Rt = R.transpose();
    return {Rt, -(Rt * p)};
  }
  /// Convert between scalar types (e.g. double constants into jets).
  template <class T>
  Pose<T> cast() const {
    Pose<T> r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r.R.m[i][j] = T(R.m[i][j]);
      r.p[i] = T(p[i]);
    }
    return r;
  }
};

/// Pure translation along z.
template <class S>
Pose<S> trans_z(const S& d) {
  Pose<S> t;
  t.p.z = d;
  return t;
}

}  // namespace loopdyn
