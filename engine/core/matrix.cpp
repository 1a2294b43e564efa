#include "matrix.h"

namespace mirage {

Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
    Matrix4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double s = 0;
            for (int k = 0; k < 4; ++k) s += a(i, k) * b(k, j);
            r(i, j) = s;
        }
    return r;
}

bool invert(const Matrix4& a, Matrix4& out) {
    // Gauss-Jordan with partial pivoting on a 4x8 augmented matrix.
    double w[4][8];
    double scale = 0;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            w[i][j] = a(i, j);
            w[i][j + 4] = i == j ? 1 : 0;
            scale = std::fmax(scale, std::fabs(a(i, j)));
        }
    if (scale == 0) return false;
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r)
            if (std::fabs(w[r][c]) > std::fabs(w[piv][c])) piv = r;
        if (std::fabs(w[piv][c]) <= 1e-12 * scale) return false;
        if (piv != c)
            for (int j = 0; j < 8; ++j) std::swap(w[c][j], w[piv][j]);
        double inv = 1.0 / w[c][c];
        for (int j = 0; j < 8; ++j) w[c][j] *= inv;
        for (int r = 0; r < 4; ++r) {
            if (r == c || w[r][c] == 0) continue;
            double f = w[r][c];
            for (int j = 0; j < 8; ++j) w[r][j] -= f * w[c][j];
        }
    }
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out(i, j) = w[i][j + 4];
    return true;
}

Vec3 transform_point(const Vec3& p, const Matrix4& m) {
    double x = p.x * m(0, 0) + p.y * m(1, 0) + p.z * m(2, 0) + m(3, 0);
    double y = p.x * m(0, 1) + p.y * m(1, 1) + p.z * m(2, 1) + m(3, 1);
    double z = p.x * m(0, 2) + p.y * m(1, 2) + p.z * m(2, 2) + m(3, 2);
    double w = p.x * m(0, 3) + p.y * m(1, 3) + p.z * m(2, 3) + m(3, 3);
    if (w != 1 && w != 0) return {x / w, y / w, z / w};
    return {x, y, z};
}

Vec3 transform_vector(const Vec3& v, const Matrix4& m) {
    return {v.x * m(0, 0) + v.y * m(1, 0) + v.z * m(2, 0), v.x * m(0, 1) + v.y * m(1, 1) + v.z * m(2, 1),
            v.x * m(0, 2) + v.y * m(1, 2) + v.z * m(2, 2)};
}

}  // namespace mirage
