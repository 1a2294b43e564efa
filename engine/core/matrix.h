// Small math for the scene database: 3-vectors and 4x4 matrices in mental ray's convention.
// Points are row vectors multiplied on the left, p' = p * M, so the translation is in the last
// row (elements 12..14) and M = A * B applies A first, then B.
#pragma once
#include <array>
#include <cmath>

namespace mirage {

struct Vec3 {
    double x = 0, y = 0, z = 0;
};

struct Matrix4 {
    std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

    static Matrix4 identity() { return {}; }
    double operator()(int row, int col) const { return m[static_cast<size_t>(row * 4 + col)]; }
    double& operator()(int row, int col) { return m[static_cast<size_t>(row * 4 + col)]; }
    bool is_identity() const { return *this == Matrix4{}; }
    bool operator==(const Matrix4&) const = default;
};

// The matrix that moves points by (x, y, z).
inline Matrix4 translation(double x, double y, double z) {
    Matrix4 m;
    m(3, 0) = x;
    m(3, 1) = y;
    m(3, 2) = z;
    return m;
}

// a * b: apply a, then b.
Matrix4 multiply(const Matrix4& a, const Matrix4& b);
// The inverse, or false if the matrix is singular (|det| below a relative epsilon).
bool invert(const Matrix4& a, Matrix4& out);
// p * M for a point (w = 1, with the homogeneous divide).
Vec3 transform_point(const Vec3& p, const Matrix4& m);
// v * M for a direction (w = 0).
Vec3 transform_vector(const Vec3& v, const Matrix4& m);

}  // namespace mirage
