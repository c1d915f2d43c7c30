// The pure math part of the shader API (plugins/api/api_math.cpp), each function checked
// against an independent closed form: inverse times matrix is the identity, rotations of the
// axes, Snell's law, the mirror law, the drand48 family of the C library, finite differences of
// the noise, moments of the sampled directions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "shader.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

miVector vec(double x, double y, double z) { return {float(x), float(y), float(z)}; }
double dot(const miVector& a, const miVector& b) {
  return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z;
}
double norm(const miVector& a) { return std::sqrt(dot(a, a)); }
miVector unit(const miVector& a) {
  double l = norm(a);
  return vec(a.x / l, a.y / l, a.z / l);
}
miVector cross(const miVector& a, const miVector& b) {
  return vec(double(a.y) * b.z - double(a.z) * b.y, double(a.z) * b.x - double(a.x) * b.z,
             double(a.x) * b.y - double(a.y) * b.x);
}

#define EXPECT_VEC_NEAR(v, ex, ey, ez, tol) \
  do {                                      \
    EXPECT_NEAR((v).x, (ex), (tol));        \
    EXPECT_NEAR((v).y, (ey), (tol));        \
    EXPECT_NEAR((v).z, (ez), (tol));        \
  } while (0)

// A small deterministic generator for the test data (independent of the code under test).
struct TestRandom {
  std::uint64_t s;
  explicit TestRandom(std::uint64_t seed) : s(seed * 2654435761u + 1) {}
  double next() {  // [0,1)
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(s >> 11) * (1.0 / 9007199254740992.0);
  }
  double in(double lo, double hi) { return lo + (hi - lo) * next(); }
  miVector direction() {
    double z = in(-1, 1), phi = in(0, 2 * kPi), r = std::sqrt(1 - z * z);
    return vec(r * std::cos(phi), r * std::sin(phi), z);
  }
};

// Double precision product of two row-major 4x4 matrices, for checking.
void product(double out[16], const miScalar* a, const miScalar* b) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += double(a[4 * i + k]) * b[4 * k + j];
      out[4 * i + j] = s;
    }
}

void expectIdentity(const double m[16], double tol) {
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], i % 5 == 0 ? 1.0 : 0.0, tol) << "element " << i;
}

void translation(miMatrix m, double x, double y, double z) {
  mi_matrix_ident(m);
  m[12] = float(x);
  m[13] = float(y);
  m[14] = float(z);
}

void scaling(miMatrix m, double x, double y, double z) {
  mi_matrix_ident(m);
  m[0] = float(x);
  m[5] = float(y);
  m[10] = float(z);
}

// A state that only has the fields the direction functions read.
miState rayState(const miVector& dir, const miVector& normal) {
  miState s;
  std::memset(&s, 0, sizeof s);
  s.dir = unit(dir);
  s.normal = unit(normal);
  s.normal_geom = s.normal;
  s.dot_nd = float(dot(s.dir, s.normal));
  return s;
}

// Incoming direction at angle theta from the normal +Z (coming down onto the surface) in the
// plane spanned by Z and the azimuth phi.
miVector incoming(double theta, double phi) {
  return vec(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta));
}

// ---------------------------------------------------------------------------------------------
// Matrices

TEST(ApiMath, IdentityAndNullMatrices) {
  miMatrix m;
  std::memset(m, 0x7f, sizeof m);
  mi_matrix_ident(m);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(m[i], i % 5 == 0 ? 1.0f : 0.0f);
  EXPECT_TRUE(mi_matrix_isident(m));
  EXPECT_FALSE(mi_matrix_isnull(m));
  m[7] = 1e-7f;
  EXPECT_FALSE(mi_matrix_isident(m));
  mi_matrix_null(m);
  EXPECT_TRUE(mi_matrix_isnull(m));
  EXPECT_FALSE(mi_matrix_isident(m));
  m[15] = -0.5f;
  EXPECT_FALSE(mi_matrix_isnull(m));
}

TEST(ApiMath, ProductAppliesTheFirstMatrixFirst) {
  miMatrix t, s, ts, st;
  translation(t, 1, 2, 3);
  scaling(s, 2, 3, 4);
  mi_matrix_prod(ts, t, s);  // translate, then scale: the translation gets scaled
  mi_matrix_prod(st, s, t);  // scale, then translate
  const float expectTs[16] = {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 2, 6, 12, 1};
  const float expectSt[16] = {2, 0, 0, 0, 0, 3, 0, 0, 0, 0, 4, 0, 1, 2, 3, 1};
  for (int i = 0; i < 16; ++i) {
    EXPECT_FLOAT_EQ(ts[i], expectTs[i]) << i;
    EXPECT_FLOAT_EQ(st[i], expectSt[i]) << i;
  }
  miVector p = vec(1, 1, 1), r;
  mi_point_transform(&r, &p, ts);
  EXPECT_VEC_NEAR(r, 4, 9, 16, 1e-6);

  // The result may be one of the operands.
  TestRandom rnd(1);
  miMatrix a, b, ab;
  for (int i = 0; i < 16; ++i) {
    a[i] = float(rnd.in(-2, 2));
    b[i] = float(rnd.in(-2, 2));
  }
  double ref[16];
  product(ref, a, b);
  mi_matrix_prod(ab, a, b);
  mi_matrix_prod(a, a, b);
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(ab[i], ref[i], 1e-5);
    EXPECT_EQ(a[i], ab[i]);
  }
}

TEST(ApiMath, InverseOfRandomWellConditionedMatrices) {
  TestRandom rnd(2);
  for (int trial = 0; trial < 500; ++trial) {
    miMatrix m, inv;
    for (int i = 0; i < 16; ++i) m[i] = float(rnd.in(-1, 1) + (i % 5 == 0 ? 4.0 : 0.0));
    if (trial % 2) {  // mix in general (non-diagonally dominant) rotations and translations
      miMatrix rot, tmp;
      mi_matrix_rotate(rot, float(rnd.in(-3, 3)), float(rnd.in(-3, 3)), float(rnd.in(-3, 3)));
      mi_matrix_prod(tmp, m, rot);
      std::memcpy(m, tmp, sizeof m);
    }
    ASSERT_TRUE(mi_matrix_invert(inv, m));
    double left[16], right[16];
    product(left, inv, m);
    product(right, m, inv);
    expectIdentity(left, 2e-6);
    expectIdentity(right, 2e-6);
  }
}

TEST(ApiMath, InverseOfKnownMatrices) {
  // (scale then translate)^-1 = translate back, then scale back.
  miMatrix s, t, m, inv;
  scaling(s, 2, 4, 0.5);
  translation(t, 1, -2, 3);
  mi_matrix_prod(m, s, t);
  ASSERT_TRUE(mi_matrix_invert(inv, m));
  const float expect[16] = {0.5f, 0, 0, 0, 0, 0.25f, 0, 0, 0, 0, 2, 0, -0.5f, 0.5f, -6, 1};
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(inv[i], expect[i], 1e-6) << i;

  // A rotation's inverse is its transpose; inverting in place works.
  miMatrix r, rt;
  mi_matrix_rotate(r, 0.3f, -1.1f, 2.0f);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) rt[4 * i + j] = r[4 * j + i];
  ASSERT_TRUE(mi_matrix_invert(r, r));
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(r[i], rt[i], 1e-6) << i;

  // Projective matrices (last column not 0 0 0 1) are inverted too.
  miMatrix p = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, -1, 0}, pinv;
  ASSERT_TRUE(mi_matrix_invert(pinv, p));
  double id[16];
  product(id, p, pinv);
  expectIdentity(id, 1e-6);
}

TEST(ApiMath, SingularMatricesAreNotInverted) {
  miMatrix zero, r;
  mi_matrix_null(zero);
  for (float& v : r) v = 7.0f;
  EXPECT_FALSE(mi_matrix_invert(r, zero));
  for (float v : r) EXPECT_EQ(v, 7.0f);  // left unchanged

  miMatrix flat;  // projection onto the z = 0 plane
  scaling(flat, 1, 1, 0);
  EXPECT_FALSE(mi_matrix_invert(r, flat));

  // Third row = first + second: rank 3 although no row or column is zero.
  miMatrix dependent = {1, 2, 3, 4, 0.5f, -1, 2, 0.25f, 1.5f, 1, 5, 4.25f, 3, 1, -2, 1};
  EXPECT_FALSE(mi_matrix_invert(r, dependent));

  // Last column = first + second column, no row or column zero.
  miMatrix columns = {1, 2, 0.5f, 3, -2, 0.25f, 4, -1.75f, 3, 3, -1, 6, 0.5f, -4, 2, -3.5f};
  EXPECT_FALSE(mi_matrix_invert(r, columns));

  // Tiny but regular matrices are fine.
  miMatrix tiny;
  scaling(tiny, 1e-6, 1e6, 1e-3);
  ASSERT_TRUE(mi_matrix_invert(r, tiny));
  EXPECT_NEAR(r[0], 1e6, 1.0);
  EXPECT_NEAR(r[5], 1e-6, 1e-12);
}

TEST(ApiMath, RotationDeterminant) {
  miMatrix m;
  mi_matrix_rotate(m, 0.5f, 1.0f, -2.0f);
  EXPECT_NEAR(mi_matrix_rot_det(m), 1.0, 1e-6);
  scaling(m, 2, 3, -4);
  m[12] = 100;  // translation does not matter
  m[3] = 5;     // nor does the last column
  EXPECT_FLOAT_EQ(mi_matrix_rot_det(m), -24.0f);
  miMatrix shear = {1, 2, 3, 0, 0, 1, 4, 0, 5, 6, 0, 0, 0, 0, 0, 1};
  EXPECT_FLOAT_EQ(mi_matrix_rot_det(shear), 1.0f);  // 1(0-24) - 2(0-20) + 3(0-5)
}

TEST(ApiMath, RotateTurnsAxesCounterclockwise) {
  const float q = float(kPi / 2);
  miVector x = vec(1, 0, 0), y = vec(0, 1, 0), z = vec(0, 0, 1), r;
  miMatrix m;
  mi_matrix_rotate(m, q, 0, 0);  // about X: y -> z, z -> -y
  mi_vector_transform(&r, &y, m);
  EXPECT_VEC_NEAR(r, 0, 0, 1, 1e-6);
  mi_vector_transform(&r, &z, m);
  EXPECT_VEC_NEAR(r, 0, -1, 0, 1e-6);
  mi_matrix_rotate(m, 0, q, 0);  // about Y: z -> x, x -> -z
  mi_vector_transform(&r, &z, m);
  EXPECT_VEC_NEAR(r, 1, 0, 0, 1e-6);
  mi_vector_transform(&r, &x, m);
  EXPECT_VEC_NEAR(r, 0, 0, -1, 1e-6);
  mi_matrix_rotate(m, 0, 0, q);  // about Z: x -> y, y -> -x
  mi_vector_transform(&r, &x, m);
  EXPECT_VEC_NEAR(r, 0, 1, 0, 1e-6);
  mi_vector_transform(&r, &y, m);
  EXPECT_VEC_NEAR(r, -1, 0, 0, 1e-6);
  for (int i = 12; i < 15; ++i) EXPECT_EQ(m[i], 0.0f);
  EXPECT_EQ(m[15], 1.0f);
}

TEST(ApiMath, RotateAppliesXThenYThenZ) {
  const float q = float(kPi / 2);
  miMatrix m;
  miVector y = vec(0, 1, 0), r;
  // X first takes y to z, then Y takes z to x.  (Y first would leave y, then X gives z.)
  mi_matrix_rotate(m, q, q, 0);
  mi_vector_transform(&r, &y, m);
  EXPECT_VEC_NEAR(r, 1, 0, 0, 1e-6);

  // In general the matrix is Rx * Ry * Rz built from the single-axis rotations.
  const float ax = 0.4f, ay = -1.3f, az = 2.2f;
  miMatrix rx, ry, rz, rxy, expect;
  mi_matrix_rotate(rx, ax, 0, 0);
  mi_matrix_rotate(ry, 0, ay, 0);
  mi_matrix_rotate(rz, 0, 0, az);
  mi_matrix_prod(rxy, rx, ry);
  mi_matrix_prod(expect, rxy, rz);
  mi_matrix_rotate(m, ax, ay, az);
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], expect[i], 1e-6) << i;
  // And the single-axis ones have the closed form entries.
  EXPECT_NEAR(rx[5], std::cos(ax), 1e-7);
  EXPECT_NEAR(rx[6], std::sin(ax), 1e-7);
  EXPECT_NEAR(ry[2], -std::sin(ay), 1e-7);
  EXPECT_NEAR(rz[1], std::sin(az), 1e-7);
}

TEST(ApiMath, RotateAxis) {
  const float a = 0.8f;
  miMatrix m, expect;
  miVector axes[3] = {vec(1, 0, 0), vec(0, 1, 0), vec(0, 0, 1)};
  for (int k = 0; k < 3; ++k) {
    mi_matrix_rotate_axis(m, &axes[k], a);
    mi_matrix_rotate(expect, k == 0 ? a : 0, k == 1 ? a : 0, k == 2 ? a : 0);
    for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], expect[i], 1e-6) << k << " " << i;
  }
  // 120 degrees about (1,1,1) cycles the axes x -> y -> z -> x; the axis need not be unit.
  miVector diagonal = vec(2, 2, 2), r;
  mi_matrix_rotate_axis(m, &diagonal, float(2 * kPi / 3));
  mi_vector_transform(&r, &axes[0], m);
  EXPECT_VEC_NEAR(r, 0, 1, 0, 1e-6);
  mi_vector_transform(&r, &axes[1], m);
  EXPECT_VEC_NEAR(r, 0, 0, 1, 1e-6);
  mi_vector_transform(&r, &axes[2], m);
  EXPECT_VEC_NEAR(r, 1, 0, 0, 1e-6);

  // Any axis: the axis stays, lengths stay, and a perpendicular vector turns by the angle.
  TestRandom rnd(3);
  for (int trial = 0; trial < 100; ++trial) {
    miVector k = rnd.direction(), p = unit(cross(k, rnd.direction())), rk, rp;
    float angle = float(rnd.in(-3, 3));
    mi_matrix_rotate_axis(m, &k, angle);
    mi_vector_transform(&rk, &k, m);
    EXPECT_VEC_NEAR(rk, k.x, k.y, k.z, 1e-6);
    mi_vector_transform(&rp, &p, m);
    EXPECT_NEAR(norm(rp), 1.0, 1e-6);
    EXPECT_NEAR(dot(rp, p), std::cos(angle), 1e-6);
    // counterclockwise: (p x rp) points along k with length sin(angle)
    EXPECT_NEAR(dot(cross(p, rp), k), std::sin(angle), 1e-6);
    EXPECT_NEAR(mi_matrix_rot_det(m), 1.0, 1e-6);
  }
  miVector none = vec(0, 0, 0);
  mi_matrix_rotate_axis(m, &none, 1.0f);
  EXPECT_TRUE(mi_matrix_isident(m));
}

TEST(ApiMath, SolveLinearSystems) {
  // One right-hand side: a known solution.
  miMatrix a = {2, 1, 0, 0, 1, 3, 1, 0, 0, 1, 4, 1, 1, 0, 0, 5};
  const float xTrue[4] = {1, -2, 0.5f, 3};
  float b[4], x[4];
  for (int i = 0; i < 4; ++i) {
    b[i] = 0;
    for (int j = 0; j < 4; ++j) b[i] += a[4 * i + j] * xTrue[j];
  }
  ASSERT_TRUE(mi_matrix_solve(x, a, b, 1));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], xTrue[i], 1e-6);

  // Four right-hand sides forming the identity: the inverse.
  miMatrix ident, sol, inv;
  mi_matrix_ident(ident);
  ASSERT_TRUE(mi_matrix_solve(sol, a, ident, 4));
  ASSERT_TRUE(mi_matrix_invert(inv, a));
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(sol[i], inv[i], 1e-6);

  // Two right-hand sides stored row-major (4 rows of 2), solved in place.
  float bx[8];
  for (int i = 0; i < 4; ++i) {
    bx[2 * i] = b[i];
    bx[2 * i + 1] = 2 * b[i] + a[4 * i + 3];  // solution 2 xTrue + e3
  }
  ASSERT_TRUE(mi_matrix_solve(bx, a, bx, 2));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(bx[2 * i], xTrue[i], 1e-6);
    EXPECT_NEAR(bx[2 * i + 1], 2 * xTrue[i] + (i == 3 ? 1 : 0), 1e-5);
  }

  // The barycentric mapping of mental ray's lightmap shader: rows are homogeneous triangle
  // corners; solving corners * X = I gives X with corner * X = its barycentric unit vector.
  miMatrix corners;
  mi_matrix_ident(corners);
  const float px[3] = {10, 50, 20}, py[3] = {5, 15, 40};
  for (int i = 0; i < 3; ++i) {
    corners[4 * i] = px[i];
    corners[4 * i + 1] = py[i];
    corners[4 * i + 2] = 1;
  }
  miMatrix toBary;
  ASSERT_TRUE(mi_matrix_solve(toBary, corners, ident, 4));
  miVector centroid = vec((10 + 50 + 20) / 3.0, (5 + 15 + 40) / 3.0, 1), bary;
  mi_vector_transform(&bary, &centroid, toBary);
  EXPECT_VEC_NEAR(bary, 1 / 3.0, 1 / 3.0, 1 / 3.0, 1e-5);
  miVector second = vec(50, 15, 1);
  mi_vector_transform(&bary, &second, toBary);
  EXPECT_VEC_NEAR(bary, 0, 1, 0, 1e-5);

  miMatrix singular;
  scaling(singular, 1, 0, 1);
  EXPECT_FALSE(mi_matrix_solve(x, singular, b, 1));
  EXPECT_FALSE(mi_matrix_solve(x, a, b, 0));
}

TEST(ApiMath, PointAndVectorTransform) {
  miMatrix m;
  translation(m, 1, 2, 3);
  miVector v = vec(4, 5, 6), r;
  mi_point_transform(&r, &v, m);
  EXPECT_VEC_NEAR(r, 5, 7, 9, 1e-6);
  mi_vector_transform(&r, &v, m);  // directions ignore the translation
  EXPECT_VEC_NEAR(r, 4, 5, 6, 1e-6);
  mi_vector_transform_T(&r, &v, m);
  EXPECT_VEC_NEAR(r, 4, 5, 6, 1e-6);

  // General matrix: compare with the row-vector formula; results may alias the input.
  TestRandom rnd(4);
  miMatrix g;
  for (float& e : g) e = float(rnd.in(-2, 2));
  g[3] = g[7] = g[11] = 0;
  g[15] = 1;
  miVector p = vec(0.3, -1.2, 2.5), q = p;
  mi_point_transform(&q, &q, g);
  for (int j = 0; j < 3; ++j) {
    double e = p.x * g[j] + p.y * g[4 + j] + p.z * g[8 + j] + g[12 + j];
    EXPECT_NEAR((&q.x)[j], e, 1e-5);
  }
  q = p;
  mi_vector_transform_T(&q, &q, g);
  for (int j = 0; j < 3; ++j) {
    double e = p.x * g[4 * j] + p.y * g[4 * j + 1] + p.z * g[4 * j + 2];
    EXPECT_NEAR((&q.x)[j], e, 1e-5);
  }

  // A perspective matrix: w = z, so the point is divided by its z.
  miMatrix persp;
  mi_matrix_ident(persp);
  persp[11] = 1;
  persp[15] = 0;
  miVector pp = vec(2, 4, 8);
  mi_point_transform(&r, &pp, persp);
  EXPECT_VEC_NEAR(r, 0.25, 0.5, 1, 1e-7);
  mi_vector_transform(&r, &pp, persp);  // no divide for directions
  EXPECT_VEC_NEAR(r, 2, 4, 8, 1e-7);
}

TEST(ApiMath, NormalTransformKeepsNormalsPerpendicular) {
  miMatrix s, rot, m, inv;
  scaling(s, 3, 0.5, 2);
  mi_matrix_rotate(rot, 0.3f, 0.9f, -0.2f);
  mi_matrix_prod(m, s, rot);
  m[12] = 4;  // translation has no effect on either
  ASSERT_TRUE(mi_matrix_invert(inv, m));
  TestRandom rnd(5);
  for (int trial = 0; trial < 100; ++trial) {
    miVector n = rnd.direction(), t = unit(cross(n, rnd.direction())), tn, nn;
    mi_vector_transform(&tn, &t, m);
    mi_vector_transform_T(&nn, &n, inv);
    EXPECT_NEAR(dot(tn, nn) / (norm(tn) * norm(nn)), 0.0, 1e-5);
  }
}

// ---------------------------------------------------------------------------------------------
// Spline

TEST(ApiMath, SplinePassesThroughControlPoints) {
  const float ctl[7] = {0.3f, -1.0f, 2.5f, 2.0f, 0.0f, 4.0f, -3.0f};
  for (int n = 2; n <= 7; ++n)
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(mi_spline(float(i) / float(n - 1), n, ctl), ctl[i], 1e-6) << n << " " << i;
  EXPECT_EQ(mi_spline(0.7f, 1, ctl), ctl[0]);
}

TEST(ApiMath, SplineIsCatmullRom) {
  // The Catmull-Rom value halfway between p1 and p2 is (-p0 + 9 p1 + 9 p2 - p3) / 16.
  const float ctl[5] = {1.0f, 3.0f, -2.0f, 5.0f, 0.5f};
  for (int seg = 1; seg <= 2; ++seg) {
    float t = float((seg + 0.5) / 4.0);
    double e = (-ctl[seg - 1] + 9.0 * ctl[seg] + 9.0 * ctl[seg + 1] - ctl[seg + 2]) / 16.0;
    EXPECT_NEAR(mi_spline(t, 5, ctl), e, 1e-5) << seg;
  }
  // At the interior knots the slope is the central difference of the neighbours (in t units:
  // (p[i+1] - p[i-1]) / 2 per knot interval), continuous from both sides.
  for (int i = 1; i <= 3; ++i) {
    double t = i / 4.0, h = 1e-3;
    double left = (mi_spline(float(t), 5, ctl) - mi_spline(float(t - h), 5, ctl)) / h;
    double right = (mi_spline(float(t + h), 5, ctl) - mi_spline(float(t), 5, ctl)) / h;
    double e = (ctl[i + 1] - ctl[i - 1]) / 2.0 * 4.0;
    EXPECT_NEAR(left, e, 0.05 * std::fabs(e) + 0.2) << i;
    EXPECT_NEAR(right, e, 0.05 * std::fabs(e) + 0.2) << i;
  }
}

TEST(ApiMath, SplineReproducesLinearDataAndClamps) {
  const float two[2] = {1.0f, 3.0f};
  const float line[6] = {-1.0f, 0.0f, 1.0f, 2.0f, 3.0f, 4.0f};
  for (int k = 0; k <= 100; ++k) {
    float t = float(k) / 100.0f;
    EXPECT_NEAR(mi_spline(t, 2, two), 1.0 + 2.0 * t, 1e-6);
    EXPECT_NEAR(mi_spline(t, 6, line), -1.0 + 5.0 * t, 1e-5);
  }
  EXPECT_FLOAT_EQ(mi_spline(-0.5f, 6, line), -1.0f);
  EXPECT_FLOAT_EQ(mi_spline(1.5f, 6, line), 4.0f);
}

// ---------------------------------------------------------------------------------------------
// Random numbers

TEST(ApiMath, RandomFollowsTheDrand48Family) {
  unsigned short mine[3] = {0x1234, 0xABCD, 0x5678}, libc[3] = {0x1234, 0xABCD, 0x5678};
  for (int i = 0; i < 1000; ++i) {
    float expect = float(erand48(libc));
    if (expect >= 1.0f) expect = std::nextafter(1.0f, 0.0f);
    ASSERT_EQ(mi_erandom(mine), expect) << i;
    ASSERT_EQ(mine[0], libc[0]);
    ASSERT_EQ(mine[1], libc[1]);
    ASSERT_EQ(mine[2], libc[2]);
  }
  mi_srandom(987654321L);
  srand48(987654321L);
  for (int i = 0; i < 1000; ++i) {
    float expect = float(drand48());
    if (expect >= 1.0f) expect = std::nextafter(1.0f, 0.0f);
    ASSERT_EQ(mi_random(), expect) << i;
  }
  // Reseeding restarts the sequence.
  mi_srandom(42);
  float first = mi_random();
  mi_srandom(42);
  EXPECT_EQ(mi_random(), first);
}

TEST(ApiMath, RandomIsUniformInTheUnitInterval) {
  mi_srandom(7);
  unsigned short seed[3] = {1, 2, 3};
  const int n = 100000;
  double sum = 0, sum2 = 0, esum = 0;
  for (int i = 0; i < n; ++i) {
    float r = mi_random(), e = mi_erandom(seed);
    ASSERT_GE(r, 0.0f);
    ASSERT_LT(r, 1.0f);
    ASSERT_GE(e, 0.0f);
    ASSERT_LT(e, 1.0f);
    sum += r;
    sum2 += double(r) * r;
    esum += e;
  }
  double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(var, 1.0 / 12.0, 0.002);
  EXPECT_NEAR(esum / n, 0.5, 0.005);
}

TEST(ApiMath, ParallelRandomIsOneStreamPerThreadNumber) {
  auto draw = [](short thread, std::vector<double>* out) {
    miState s;
    std::memset(&s, 0, sizeof s);
    s.thread = thread;
    for (int i = 0; i < 20000; ++i) out->push_back(mi_par_random(&s));
  };
  std::vector<double> a, b, c;
  std::thread ta(draw, short(3), &a), tb(draw, short(3), &b), tc(draw, short(4), &c);
  ta.join();
  tb.join();
  tc.join();
  EXPECT_EQ(a, b);  // the same thread number gives the same sequence
  EXPECT_NE(a, c);
  double sum = 0;
  for (double v : c) {
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    sum += v;
  }
  EXPECT_NEAR(sum / double(c.size()), 0.5, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Noise

struct NoiseCase {
  const char* name;
  int dim;
  bool uniform;
};
const NoiseCase kNoises[] = {{"noise_1d", 1, false}, {"unoise_1d", 1, true},
                             {"noise_2d", 2, false}, {"unoise_2d", 2, true},
                             {"noise_3d", 3, false}, {"unoise_3d", 3, true}};

// Value and gradient of one of the six noise functions at p (unused coordinates ignored).
double noiseAt(const NoiseCase& c, const float p[3], double g[3]) {
  float gx = 0, gy = 0;
  miVector pv = {p[0], p[1], p[2]}, gv = {0, 0, 0};
  double v = 0;
  switch (c.dim) {
    case 1:
      v = c.uniform ? mi_unoise_1d_grad(p[0], &gx) : mi_noise_1d_grad(p[0], &gx);
      g[0] = gx;
      break;
    case 2:
      v = c.uniform ? mi_unoise_2d_grad(p[0], p[1], &gx, &gy)
                    : mi_noise_2d_grad(p[0], p[1], &gx, &gy);
      g[0] = gx;
      g[1] = gy;
      break;
    default:
      v = c.uniform ? mi_unoise_3d_grad(&pv, &gv) : mi_noise_3d_grad(&pv, &gv);
      g[0] = gv.x;
      g[1] = gv.y;
      g[2] = gv.z;
  }
  return v;
}

double plainNoiseAt(const NoiseCase& c, const float p[3]) {
  miVector pv = {p[0], p[1], p[2]};
  switch (c.dim) {
    case 1: return c.uniform ? mi_unoise_1d(p[0]) : mi_noise_1d(p[0]);
    case 2: return c.uniform ? mi_unoise_2d(p[0], p[1]) : mi_noise_2d(p[0], p[1]);
    default: return c.uniform ? mi_unoise_3d(&pv) : mi_noise_3d(&pv);
  }
}

TEST(ApiMath, NoiseStaysInTheUnitInterval) {
  for (const NoiseCase& c : kNoises) {
    TestRandom rnd(10 + c.dim);
    double lo = 1, hi = 0, sum = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
      float p[3] = {float(rnd.in(-300, 300)), float(rnd.in(-300, 300)), float(rnd.in(-300, 300))};
      double g[3];
      double v = noiseAt(c, p, g);
      ASSERT_EQ(v, plainNoiseAt(c, p)) << c.name;  // the _grad form returns the same value
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      sum += v;
    }
    EXPECT_GE(lo, 0.0) << c.name;
    EXPECT_LE(hi, 1.0) << c.name;
    EXPECT_NEAR(sum / n, 0.5, 0.01) << c.name;  // symmetric about 1/2
    EXPECT_GT(hi - lo, c.uniform ? 0.9 : 0.5) << c.name;  // and really varies
  }
  // Far away and at odd inputs it still answers inside [0,1].
  const float odd[] = {1e30f, -1e30f, 16777216.5f, -0.0f, 1e-30f};
  for (float x : odd) {
    float v = mi_noise_1d(x);
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST(ApiMath, NoiseIsOneHalfAtLatticePoints) {
  for (const NoiseCase& c : kNoises)
    for (int i = -3; i <= 3; ++i) {
      float p[3] = {float(i), float(2 - i), float(i * i)};
      EXPECT_FLOAT_EQ(float(plainNoiseAt(c, p)), 0.5f) << c.name << " " << i;
    }
}

TEST(ApiMath, NoiseGradientsMatchCentralDifferences) {
  for (const NoiseCase& c : kNoises) {
    TestRandom rnd(20 + c.dim + (c.uniform ? 100 : 0));
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
      float p[3] = {float(rnd.in(-20, 20)), float(rnd.in(-20, 20)), float(rnd.in(-20, 20))};
      double g[3];
      noiseAt(c, p, g);
      for (int a = 0; a < c.dim; ++a) {
        float plus[3] = {p[0], p[1], p[2]}, minus[3] = {p[0], p[1], p[2]};
        plus[a] = float(p[a] + 1e-3);
        minus[a] = float(p[a] - 1e-3);
        double step = double(plus[a]) - double(minus[a]);  // the step floats really make
        double fd = (plainNoiseAt(c, plus) - plainNoiseAt(c, minus)) / step;
        double err = std::fabs(fd - g[a]);
        worst = std::max(worst, err);
        ASSERT_NEAR(g[a], fd, 2e-3 + 1e-2 * std::fabs(fd))
            << c.name << " axis " << a << " at " << p[0] << " " << p[1] << " " << p[2];
      }
    }
    EXPECT_LT(worst, 5e-3) << c.name;
  }
}

TEST(ApiMath, NoiseIsContinuousAcrossCellBoundaries) {
  // Straddling the integer planes, where the lattice cell changes, the difference of the values
  // is what the gradient predicts for the tiny step.
  for (const NoiseCase& c : kNoises) {
    TestRandom rnd(30 + c.dim);
    for (int i = 0; i < 2000; ++i) {
      float p[3] = {float(rnd.in(-50, 50)), float(rnd.in(-50, 50)), float(rnd.in(-50, 50))};
      int axis = i % c.dim;
      p[axis] = std::round(p[axis]);
      float lo[3] = {p[0], p[1], p[2]}, hi[3] = {p[0], p[1], p[2]};
      lo[axis] = std::nextafter(p[axis], -1e9f);
      hi[axis] = std::nextafter(p[axis], 1e9f);
      double g[3];
      noiseAt(c, p, g);
      double jump = plainNoiseAt(c, hi) - plainNoiseAt(c, lo);
      double predicted = g[axis] * (double(hi[axis]) - double(lo[axis]));
      ASSERT_NEAR(jump, predicted, 2e-7) << c.name << " at " << p[0] << " " << p[1] << " " << p[2];
    }
  }
}

TEST(ApiMath, UniformNoiseIsMoreEvenlySpread) {
  for (int dim = 1; dim <= 3; ++dim) {
    const NoiseCase& plain = kNoises[2 * (dim - 1)];
    const NoiseCase& uniform = kNoises[2 * (dim - 1) + 1];
    TestRandom rnd(40 + dim);
    const int n = 100000;
    std::vector<double> a, b;
    for (int i = 0; i < n; ++i) {
      float p[3] = {float(rnd.in(-200, 200)), float(rnd.in(-200, 200)), float(rnd.in(-200, 200))};
      a.push_back(plainNoiseAt(plain, p));
      b.push_back(plainNoiseAt(uniform, p));
    }
    // Kolmogorov-Smirnov distance to the uniform distribution on [0,1].
    auto ks = [](std::vector<double>& v) {
      std::sort(v.begin(), v.end());
      double d = 0;
      for (size_t i = 0; i < v.size(); ++i)
        d = std::max(d, std::fabs(v[i] - (double(i) + 0.5) / double(v.size())));
      return d;
    };
    double dPlain = ks(a), dUniform = ks(b);
    EXPECT_GT(dPlain, 0.1) << dim;
    EXPECT_LT(dUniform, 0.04) << dim;
  }
}

// ---------------------------------------------------------------------------------------------
// Directions

TEST(ApiMath, ReflectionMirrorsAboutTheNormal) {
  TestRandom rnd(50);
  for (int trial = 0; trial < 1000; ++trial) {
    miVector n = rnd.direction(), d = rnd.direction();
    if (dot(d, n) > 0) d = vec(-d.x, -d.y, -d.z);  // coming towards the surface
    miState s = rayState(d, n);
    miVector r, spec;
    mi_reflection_dir(&r, &s);
    mi_reflection_dir_specular(&spec, &s);
    EXPECT_NEAR(norm(r), 1.0, 1e-6);
    // angle of incidence = angle of reflection, on the other side
    EXPECT_NEAR(dot(r, s.normal), -dot(s.dir, s.normal), 1e-6);
    // in the plane of incidence
    EXPECT_NEAR(dot(r, cross(s.dir, s.normal)), 0.0, 1e-6);
    // the closed form d - 2 (d.n) n
    double k = 2 * dot(s.dir, s.normal);
    EXPECT_VEC_NEAR(r, s.dir.x - k * s.normal.x, s.dir.y - k * s.normal.y,
                    s.dir.z - k * s.normal.z, 1e-6);
    EXPECT_EQ(spec.x, r.x);
    EXPECT_EQ(spec.y, r.y);
    EXPECT_EQ(spec.z, r.z);
  }
}

TEST(ApiMath, ReflectionStaysAboveTheGeometricSurface) {
  // A grazing ray (10 degrees above the surface) and a shading normal bumped 7 degrees away
  // from it would reflect into the surface.
  miState s = rayState(incoming(80 * kPi / 180, 0), vec(0, 0, 1));
  s.normal = vec(std::sin(7 * kPi / 180), 0, std::cos(7 * kPi / 180));
  s.dot_nd = float(dot(s.dir, s.normal));
  ASSERT_LT(s.dot_nd, 0.0f);  // the bumped normal still faces the ray
  miVector naive;
  double k = 2 * s.dot_nd;
  naive = vec(s.dir.x - k * s.normal.x, s.dir.y - k * s.normal.y, s.dir.z - k * s.normal.z);
  ASSERT_LT(dot(naive, s.normal_geom), 0.0);
  miVector r;
  mi_reflection_dir(&r, &s);
  EXPECT_GT(dot(r, s.normal_geom), 0.0);
  EXPECT_NEAR(norm(r), 1.0, 1e-6);
}

TEST(ApiMath, RefractionObeysSnellsLaw) {
  TestRandom rnd(60);
  const double iors[][2] = {{1.0, 1.5}, {1.5, 1.0}, {1.0, 2.4}, {1.33, 1.0}, {1.2, 1.7}};
  for (const auto& ior : iors) {
    double critical = ior[0] > ior[1] ? std::asin(ior[1] / ior[0]) : kPi / 2;
    for (int trial = 0; trial < 300; ++trial) {
      double theta = rnd.in(0, critical * 0.999);
      miState s = rayState(incoming(theta, rnd.in(0, 2 * kPi)), vec(0, 0, 1));
      miVector t;
      ASSERT_TRUE(mi_refraction_dir(&t, &s, float(ior[0]), float(ior[1])));
      EXPECT_NEAR(norm(t), 1.0, 1e-6);
      EXPECT_LT(t.z, 0.0f);  // continues through the surface
      double sin1 = norm(cross(s.dir, s.normal)), sin2 = norm(cross(t, s.normal));
      EXPECT_NEAR(ior[0] * sin1, ior[1] * sin2, 2e-5) << theta;
      EXPECT_NEAR(dot(t, cross(s.dir, s.normal)), 0.0, 1e-6);  // in the plane of incidence
    }
  }
  // Normal incidence goes straight through; equal indices change nothing.
  miState s = rayState(vec(0, 0, -1), vec(0, 0, 1));
  miVector t;
  ASSERT_TRUE(mi_refraction_dir(&t, &s, 1.0f, 1.5f));
  EXPECT_VEC_NEAR(t, 0, 0, -1, 1e-7);
  s = rayState(incoming(0.7, 1.0), vec(0, 0, 1));
  ASSERT_TRUE(mi_refraction_dir(&t, &s, 1.3f, 1.3f));
  EXPECT_VEC_NEAR(t, s.dir.x, s.dir.y, s.dir.z, 1e-7);
}

TEST(ApiMath, RefractionReportsTotalInternalReflection) {
  const double critical = std::asin(1.0 / 1.5);  // about 41.8 degrees, glass to air
  miVector t, r;
  miState below = rayState(incoming(critical - 0.01, 0.3), vec(0, 0, 1));
  EXPECT_TRUE(mi_refraction_dir(&t, &below, 1.5f, 1.0f));
  EXPECT_NEAR(norm(cross(t, below.normal)), 1.5 * std::sin(critical - 0.01), 1e-5);
  for (double over : {0.01, 0.2, 0.7}) {
    miState s = rayState(incoming(critical + over, 0.3), vec(0, 0, 1));
    EXPECT_FALSE(mi_refraction_dir(&t, &s, 1.5f, 1.0f)) << over;
    mi_reflection_dir(&r, &s);
    EXPECT_VEC_NEAR(t, r.x, r.y, r.z, 1e-7);  // the reflection direction is left in *dir
    EXPECT_FALSE(mi_transmission_dir_specular(&t, &s, 1.5f, 1.0f));
  }
}

TEST(ApiMath, TransmissionDirSpecularIsRefraction) {
  TestRandom rnd(61);
  for (int trial = 0; trial < 100; ++trial) {
    miState s = rayState(incoming(rnd.in(0, 1.5), rnd.in(0, 6)), vec(0, 0, 1));
    miVector a, b;
    miBoolean ra = mi_refraction_dir(&a, &s, 1.0f, 1.6f);
    miBoolean rb = mi_transmission_dir_specular(&b, &s, 1.0f, 1.6f);
    EXPECT_EQ(ra, rb);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
  }
}

TEST(ApiMath, GlossyReflectionSpreadsAroundTheMirrorDirection) {
  miState s = rayState(incoming(0.6, 0.4), vec(0, 0, 1));
  miVector mirror, r;
  mi_reflection_dir(&mirror, &s);
  const double sharp[2] = {0.0, 0.37};
  mi_reflection_dir_glossy_x(&r, &s, 10.0f, sharp);
  EXPECT_VEC_NEAR(r, mirror.x, mirror.y, mirror.z, 1e-6);

  auto meanAngle = [&](float shiny) {
    double sum = 0;
    int count = 0;
    for (int i = 0; i < 32; ++i)
      for (int j = 0; j < 32; ++j) {
        const double sample[2] = {(i + 0.5) / 32, (j + 0.5) / 32};
        miVector g;
        mi_reflection_dir_glossy_x(&g, &s, shiny, sample);
        EXPECT_NEAR(norm(g), 1.0, 1e-6);
        EXPECT_GE(g.z, 0.0f);  // above the surface
        sum += std::acos(std::min(1.0, dot(g, mirror)));
        ++count;
      }
    return sum / count;
  };
  double rough = meanAngle(5), medium = meanAngle(20), sharpest = meanAngle(200);
  EXPECT_GT(rough, medium);
  EXPECT_GT(medium, sharpest);
  EXPECT_LT(sharpest, 0.02);
  // Ward: the half-vector tilt is atan(sqrt(-ln(1-s0)) / shiny); the reflection turns by
  // about twice that.  Its mean over s0 is sqrt(pi)/2 / shiny for the tangent.
  EXPECT_NEAR(medium, 2 * std::sqrt(kPi) / 2 / 20, 0.02);
}

TEST(ApiMath, AnisotropicGlossySpreadsAlongTheRougherTangent) {
  miState s = rayState(vec(0, 0, -1), vec(0, 0, 1));  // straight down: mirror is +Z
  miVector u = vec(1, 0, 0), v = vec(0, 1, 0);
  double spreadU = 0, spreadV = 0;
  for (int i = 0; i < 32; ++i)
    for (int j = 0; j < 32; ++j) {
      const double sample[2] = {(i + 0.5) / 32, (j + 0.5) / 32};
      miVector r;
      mi_reflection_dir_anisglossy_x(&r, &s, &u, &v, 4.0f, 40.0f, sample);
      EXPECT_NEAR(norm(r), 1.0, 1e-6);
      EXPECT_GE(r.z, 0.0f);
      spreadU += std::fabs(r.x);
      spreadV += std::fabs(r.y);
    }
  EXPECT_GT(spreadU, 5 * spreadV);
  const double sharp[2] = {0.0, 0.8};
  miVector r;
  mi_reflection_dir_anisglossy_x(&r, &s, &u, &v, 4.0f, 40.0f, sharp);
  EXPECT_VEC_NEAR(r, 0, 0, 1, 1e-6);
}

TEST(ApiMath, DiffuseDirectionsAreCosineDistributed) {
  TestRandom rnd(70);
  for (int trial = 0; trial < 5; ++trial) {
    miVector n = rnd.direction(), d = rnd.direction();
    if (dot(d, n) > 0) d = vec(-d.x, -d.y, -d.z);
    miState s = rayState(d, n);
    double sumR = 0, sumT = 0, sumR2 = 0;
    const int k = 64;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        const double sample[2] = {(i + 0.5) / k, (j + 0.5) / k};
        miVector r, t;
        mi_reflection_dir_diffuse_x(&r, &s, sample);
        mi_transmission_dir_diffuse_x(&t, &s, sample);
        EXPECT_NEAR(norm(r), 1.0, 1e-6);
        EXPECT_NEAR(norm(t), 1.0, 1e-6);
        double cr = dot(r, s.normal), ct = -dot(t, s.normal);
        ASSERT_GT(cr, 0.0);  // the side the ray comes from
        ASSERT_GT(ct, 0.0);  // the far side
        sumR += cr;
        sumR2 += cr * cr;
        sumT += ct;
      }
    // For the density cos(theta)/pi: E[cos] = 2/3, E[cos^2] = 1/2.
    EXPECT_NEAR(sumR / (k * k), 2.0 / 3.0, 2e-3);
    EXPECT_NEAR(sumR2 / (k * k), 0.5, 2e-3);
    EXPECT_NEAR(sumT / (k * k), 2.0 / 3.0, 2e-3);
  }
}

TEST(ApiMath, GlossyTransmissionSpreadsAroundTheRefraction) {
  miState s = rayState(incoming(0.5, 1.1), vec(0, 0, 1));
  miVector smooth, t;
  ASSERT_TRUE(mi_refraction_dir(&smooth, &s, 1.0f, 1.5f));
  const double sharp[2] = {0.0, 0.2};
  ASSERT_TRUE(mi_transmission_dir_glossy_x(&t, &s, 1.0f, 1.5f, 10.0f, sharp));
  EXPECT_VEC_NEAR(t, smooth.x, smooth.y, smooth.z, 1e-6);
  double sum = 0;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      const double sample[2] = {(i + 0.5) / 16, (j + 0.5) / 16};
      ASSERT_TRUE(mi_transmission_dir_glossy_x(&t, &s, 1.0f, 1.5f, 30.0f, sample));
      EXPECT_NEAR(norm(t), 1.0, 1e-6);
      EXPECT_LT(t.z, 0.0f);
      sum += std::acos(std::min(1.0, dot(t, smooth)));
    }
  EXPECT_GT(sum / 256, 0.002);
  EXPECT_LT(sum / 256, 0.1);
  // Past the critical angle it reports total internal reflection, leaving a reflection.
  miState glass = rayState(incoming(1.2, 0.0), vec(0, 0, 1));
  EXPECT_FALSE(mi_transmission_dir_glossy_x(&t, &glass, 1.5f, 1.0f, 30.0f, sharp));
  EXPECT_GT(t.z, 0.0f);
}

// mi_sample: n points then miFALSE, each in [0, 1); each dimension uniform; a 2D loop of 256
// points puts 16 in every cell of a 4 x 4 grid, give or take a few (low discrepancy; random
// points would stray by about 4); the same state gives the same points, another pixel others.
TEST(ApiMath, SamplesAreLowDiscrepancyPointsKeyedToThePixel) {
  miState state;
  std::memset(&state, 0, sizeof state);
  state.raster_x = 12.5f;
  state.raster_y = 7.25f;
  const miUint n = 256;
  double s[2];
  int instance = 0, count = 0, cells[16] = {};
  std::vector<double> first;
  while (mi_sample(s, &instance, &state, 2, &n)) {
    ASSERT_GE(s[0], 0.0);
    ASSERT_LT(s[0], 1.0);
    ASSERT_GE(s[1], 0.0);
    ASSERT_LT(s[1], 1.0);
    ++cells[int(s[0] * 4) + 4 * int(s[1] * 4)];
    first.push_back(s[0]);
    ++count;
  }
  EXPECT_EQ(count, 256);
  EXPECT_EQ(instance, 256);
  for (int c : cells) {
    EXPECT_GE(c, 13);
    EXPECT_LE(c, 19);
  }
  double mean = 0;
  for (double v : first) mean += v / first.size();
  EXPECT_NEAR(mean, 0.5, 0.01);
  instance = 0;
  ASSERT_TRUE(mi_sample(s, &instance, &state, 2, &n));
  EXPECT_EQ(s[0], first[0]);  // the same state, the same points
  state.raster_x = 13.5f;
  instance = 0;
  ASSERT_TRUE(mi_sample(s, &instance, &state, 2, &n));
  EXPECT_NE(s[0], first[0]);  // another pixel, another rotation
  instance = 5;
  EXPECT_TRUE(mi_sample(s, &instance, &state, 1, nullptr));  // without n the sequence does not end
  EXPECT_EQ(instance, 6);
}

}  // namespace
