#pragma once
// Small fixed-size vector and symmetric-tensor types. Plain aggregates so that arrays of them are
// contiguous doubles (SoA by quantity: one array of Vec3 per vector field).
#include <cmath>

namespace csph {

struct Vec3 {
  double x = 0, y = 0, z = 0;

  constexpr double& operator[](int k) { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr double operator[](int k) const { return k == 0 ? x : (k == 1 ? y : z); }
  constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

constexpr Vec3 operator+(Vec3 a, const Vec3& b) {
  return a += b;
}
constexpr Vec3 operator-(Vec3 a, const Vec3& b) {
  return a -= b;
}
constexpr Vec3 operator-(const Vec3& a) {
  return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(double s, Vec3 a) {
  return a *= s;
}
constexpr Vec3 operator*(Vec3 a, double s) {
  return a *= s;
}
constexpr double dot(const Vec3& a, const Vec3& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(const Vec3& a) {
  return dot(a, a);
}
inline double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}

// Symmetric 3x3 tensor, components in the order of design.md section 6: xx yy zz xy yz zx.
struct SymTensor3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, yz = 0, zx = 0;

  constexpr double trace() const { return xx + yy + zz; }
  constexpr SymTensor3& operator+=(const SymTensor3& o) {
    xx += o.xx;
    yy += o.yy;
    zz += o.zz;
    xy += o.xy;
    yz += o.yz;
    zx += o.zx;
    return *this;
  }
  constexpr SymTensor3& operator*=(double s) {
    xx *= s;
    yy *= s;
    zz *= s;
    xy *= s;
    yz *= s;
    zx *= s;
    return *this;
  }
  // t = S.e
  constexpr Vec3 dot(const Vec3& e) const {
    return {xx * e.x + xy * e.y + zx * e.z, xy * e.x + yy * e.y + yz * e.z,
            zx * e.x + yz * e.y + zz * e.z};
  }
  // S:S (double contraction)
  constexpr double ddot() const {
    return xx * xx + yy * yy + zz * zz + 2.0 * (xy * xy + yz * yz + zx * zx);
  }
  constexpr SymTensor3 deviator() const {
    const double m = trace() / 3.0;
    return {xx - m, yy - m, zz - m, xy, yz, zx};
  }
};

constexpr SymTensor3 operator+(SymTensor3 a, const SymTensor3& b) {
  return a += b;
}
constexpr SymTensor3 operator*(double s, SymTensor3 a) {
  return a *= s;
}

// Full 3x3 tensor (velocity gradient), row-major: t[i][j] = d v_i / d x_j.
struct Tensor3 {
  double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  constexpr SymTensor3 sym() const {
    return {m[0][0],
            m[1][1],
            m[2][2],
            0.5 * (m[0][1] + m[1][0]),
            0.5 * (m[1][2] + m[2][1]),
            0.5 * (m[2][0] + m[0][2])};
  }
};

}  // namespace csph
