#include "engine/core/matrix.h"

#include <gtest/gtest.h>

namespace mirage {
namespace {

TEST(Matrix, RowVectorConventionPutsTranslationInTheLastRow) {
    Vec3 p = transform_point({1, 2, 3}, translation(10, 20, 30));
    EXPECT_DOUBLE_EQ(p.x, 11);
    EXPECT_DOUBLE_EQ(p.y, 22);
    EXPECT_DOUBLE_EQ(p.z, 33);
    Vec3 v = transform_vector({1, 2, 3}, translation(10, 20, 30));
    EXPECT_DOUBLE_EQ(v.x, 1);
}

TEST(Matrix, MultiplyAppliesTheLeftMatrixFirst) {
    // Rotation by 90 degrees about z (x -> y), then a translation along x.
    Matrix4 r;
    r(0, 0) = 0; r(0, 1) = 1;
    r(1, 0) = -1; r(1, 1) = 0;
    Vec3 p = transform_point({1, 0, 0}, multiply(r, translation(5, 0, 0)));
    EXPECT_NEAR(p.x, 5, 1e-12);
    EXPECT_NEAR(p.y, 1, 1e-12);
}

TEST(Matrix, InverseOfAnAffineMatrix) {
    Matrix4 m;
    m(0, 0) = 2; m(1, 1) = 4; m(2, 2) = 0.5;
    m(3, 0) = 1; m(3, 1) = -2; m(3, 2) = 3;
    Matrix4 inv;
    ASSERT_TRUE(invert(m, inv));
    Matrix4 id = multiply(m, inv);
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(id.m[static_cast<size_t>(i)], i % 5 == 0 ? 1 : 0, 1e-12);
    EXPECT_DOUBLE_EQ(inv(3, 0), -0.5);   // -1/2
    EXPECT_DOUBLE_EQ(inv(3, 1), 0.5);    //  2/4
    EXPECT_DOUBLE_EQ(inv(3, 2), -6);     // -3/0.5
}

TEST(Matrix, SingularMatrixIsReported) {
    Matrix4 m;
    m(2, 2) = 0;
    Matrix4 inv;
    EXPECT_FALSE(invert(m, inv));
    EXPECT_FALSE(invert(Matrix4{{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}}, inv));
}

}  // namespace
}  // namespace mirage
