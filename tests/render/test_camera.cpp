// The view rotation (render/camera.h): turntable and arcball. Checked against closed forms (the
// classic look-at with world up, Eigen's angle-axis) and invariances (orthonormality, a drag and
// its reverse cancel, mode switches keep the view).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "render/camera.h"

namespace dg::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

Rotation arcball(double az, double el) {
  Rotation r;
  r.azimuth_deg = az;
  r.elevation_deg = el;
  return withMode(r, RotationMode::arcball);
}

void expectOrthonormal(const Eigen::Matrix3d& m, double tol = 1e-12) {
  EXPECT_LT((m * m.transpose() - Eigen::Matrix3d::Identity()).norm(), tol) << m;
  EXPECT_NEAR(m.determinant(), 1.0, tol);
}

// The look-at the viewer used before (eye on the az/el direction, world +y as the up hint).
Eigen::Matrix3d lookAt(double az_deg, double el_deg) {
  const double az = az_deg * kDeg, el = el_deg * kDeg;
  const Vec3 back(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  const Vec3 f = -back;
  const Vec3 s = f.cross(Vec3::UnitY()).normalized();
  const Vec3 u = s.cross(f);
  Eigen::Matrix3d m;
  m << s.transpose(), u.transpose(), back.transpose();
  return m;
}

TEST(Camera, TurntableMatchesTheLookAtWithWorldUp) {
  for (double az : {-170.0, -35.0, 0.0, 35.0, 90.0, 180.0})
    for (double el : {-80.0, -22.0, 0.0, 22.0, 60.0, 85.0}) {
      Rotation r;
      r.azimuth_deg = az;
      r.elevation_deg = el;
      EXPECT_LT((r.worldToEye() - lookAt(az, el)).norm(), 1e-12) << az << " " << el;
      Camera c = fitCamera(r, 2.0, 1.5);
      // The eye sits on the az/el direction at the camera's distance; view() maps it to the origin.
      EXPECT_NEAR((c.eye() - c.distance * lookAt(az, el).row(2).transpose()).norm(), 0, 1e-9);
      const Eigen::Vector4f o = c.view() * c.eye().cast<float>().homogeneous();
      EXPECT_LT(o.head<3>().norm(), 1e-4 * c.distance);
    }
  // Straight down and up are valid (no degenerate cross product).
  for (double el : {-90.0, 90.0}) {
    Rotation r;
    r.elevation_deg = el;
    expectOrthonormal(r.worldToEye());
  }
}

TEST(Camera, ArcballRotationOfADragIsOrthonormal) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.6, 1.6);  // inside the ball and on Bell's sheet
  for (int k = 0; k < 500; ++k) {
    const Eigen::Quaterniond q = arcballRotation(U(rng), U(rng), U(rng), U(rng));
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    expectOrthonormal(q.toRotationMatrix());
  }
  // Many drags composed stay a rotation (the quaternion is renormalized each step).
  Rotation r = arcball(35, 22);
  std::uniform_real_distribution<double> P(0, 800);
  for (int k = 0; k < 2000; ++k) r = orbit(r, P(rng), P(rng) * 0.75, P(rng), P(rng) * 0.75, 800, 600);
  expectOrthonormal(r.worldToEye(), 1e-10);
  // A drag that does not move is no rotation.
  EXPECT_LT((arcballRotation(0.3, -0.2, 0.3, -0.2).toRotationMatrix() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

TEST(Camera, ArcballDragAndItsReverseReturnToTheStart) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> X(0, 900), Y(0, 500), A(-180, 180), E(-80, 80);
  for (int k = 0; k < 200; ++k) {
    const Rotation start = arcball(A(rng), E(rng));
    const double x0 = X(rng), y0 = Y(rng), x1 = X(rng), y1 = Y(rng);
    const Rotation there = orbit(start, x0, y0, x1, y1, 900, 500);
    const Rotation back = orbit(there, x1, y1, x0, y0, 900, 500);
    EXPECT_LT((back.worldToEye() - start.worldToEye()).norm(), 1e-12);
  }
  // The same in turntable mode (away from the elevation clamp).
  Rotation t;
  const Rotation moved = orbit(orbit(t, 100, 100, 160, 130, 900, 500), 160, 130, 100, 100, 900, 500);
  EXPECT_LT((moved.worldToEye() - t.worldToEye()).norm(), 1e-12);
}

TEST(Camera, HorizontalDragAtTheCentreTurnsAboutTheScreenUpAxis) {
  // Closed form: from the ball's centre (0, 0, 1) to (x, 0, √(1−x²)) is a turn by asin(x) about
  // the eye's y axis.
  for (double x : {0.05, 0.3, 0.6}) {
    const Eigen::Quaterniond q = arcballRotation(0, 0, x, 0);
    const Eigen::AngleAxisd want(std::asin(x), Vec3::UnitY());
    EXPECT_LT((q.toRotationMatrix() - want.toRotationMatrix()).norm(), 1e-12) << x;
    const Eigen::AngleAxisd left(std::asin(x), Vec3::UnitX());  // a vertical drag: about screen x
    EXPECT_LT((arcballRotation(0, 0, 0, x).toRotationMatrix() - left.inverse().toRotationMatrix()).norm(), 1e-12);
  }
  // Through orbit(): the screen's up axis (in the world) is unchanged, the right axis turns, and
  // the object turns the way of the drag: the point at the screen centre moves right.
  const Rotation r0 = arcball(35, 22);
  const Rotation r1 = orbit(r0, 450, 250, 520, 250, 900, 500);
  const Eigen::Matrix3d m0 = r0.worldToEye(), m1 = r1.worldToEye();
  EXPECT_LT((m1.row(1) - m0.row(1)).norm(), 1e-12);
  EXPECT_GT((m1.row(0) - m0.row(0)).norm(), 0.1);
  const Vec3 centre_point = m0.row(2).transpose();  // the world point seen at the centre
  EXPECT_GT((m1 * centre_point).x(), 0.1);
  // Turntable: a horizontal drag changes only the azimuth, 0.4 degree a pixel, the other way.
  Rotation t;
  const Rotation t1 = orbit(t, 450, 250, 500, 250, 900, 500);
  EXPECT_NEAR(t1.azimuth_deg, t.azimuth_deg - 20, 1e-12);
  EXPECT_EQ(t1.elevation_deg, t.elevation_deg);
}

TEST(Camera, TurntableKeepsUpUprightWhileArcballCanRoll) {
  // Circular drags around the view centre: a turntable keeps the screen's right axis level
  // (no y component: the world's +y is vertical on screen) and the world up on the upper half.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> X(0, 900), Y(0, 500);
  Rotation t;
  for (int k = 0; k < 300; ++k) {
    t = orbit(t, X(rng), Y(rng), X(rng), Y(rng), 900, 500);
    const Eigen::Matrix3d m = t.worldToEye();
    EXPECT_NEAR(m(0, 1), 0.0, 1e-12);  // right axis · world y
    EXPECT_GE(m(1, 1), 0.0);           // up axis · world y
    expectOrthonormal(m);
  }
  // Arcball: dragging around the centre (on Bell's sheet) rolls the view: the right axis tilts.
  Rotation a = arcball(35, 22);
  double x0 = 450 + 400, y0 = 250;  // beyond the ball (radius 225 px): mostly roll
  for (int k = 1; k <= 8; ++k) {
    const double ang = k * 10 * kDeg, x1 = 450 + 400 * std::cos(ang), y1 = 250 - 400 * std::sin(ang);
    a = orbit(a, x0, y0, x1, y1, 900, 500);
    x0 = x1, y0 = y1;
  }
  const Eigen::Matrix3d m = a.worldToEye();
  EXPECT_GT(std::abs(m(0, 1)), 0.3) << "the arcball did not roll the view";
  // The eye direction hardly moved: it is a roll about the view axis.
  EXPECT_GT(m.row(2).dot(arcball(35, 22).worldToEye().row(2)), 0.9);
}

TEST(Camera, ModeSwitchesKeepTheView) {
  for (double az : {-120.0, 0.0, 35.0, 170.0})
    for (double el : {-60.0, 0.0, 22.0, 89.0}) {
      Rotation t;
      t.azimuth_deg = az;
      t.elevation_deg = el;
      const Rotation a = withMode(t, RotationMode::arcball);
      EXPECT_EQ(a.mode, RotationMode::arcball);
      EXPECT_LT((a.worldToEye() - t.worldToEye()).norm(), 1e-12);  // canonical views identical
      const Rotation back = withMode(a, RotationMode::turntable);
      EXPECT_NEAR(back.azimuth_deg, az, 1e-9);
      EXPECT_NEAR(back.elevation_deg, el, 1e-9);
    }
  // An arcball view with roll goes back to the turntable view of the same eye direction, level.
  Rotation a = arcball(35, 22);
  a.orientation = (Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Vec3::UnitZ())) * a.orientation).normalized();
  const Rotation t = withMode(a, RotationMode::turntable);
  EXPECT_NEAR(t.azimuth_deg, 35, 1e-9);
  EXPECT_NEAR(t.elevation_deg, 22, 1e-9);
  EXPECT_NEAR(t.worldToEye()(0, 1), 0, 1e-12);
  // Looking straight down (beyond the turntable's ±89): elevation clamped, azimuth from the
  // screen's up axis, so the picture turns as little as possible.
  Rotation down;
  down.mode = RotationMode::arcball;
  down.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitX())) *
                     Eigen::Quaterniond(Eigen::AngleAxisd(-0.5, Vec3::UnitY()));
  ASSERT_NEAR(down.worldToEye().row(2).dot(Vec3::UnitY()), 1.0, 1e-12);
  const Rotation td = withMode(down, RotationMode::turntable);
  EXPECT_EQ(td.elevation_deg, 89);
  EXPECT_GT(td.worldToEye().row(1).dot(down.worldToEye().row(1)), 0.99);
  EXPECT_TRUE(std::isfinite(td.azimuth_deg));
  // A rotation already in the mode is returned as is.
  EXPECT_EQ(withMode(a, RotationMode::arcball).orientation.coeffs(), a.orientation.coeffs());
}

}  // namespace
}  // namespace dg::render

TEST(Camera, OrthographicKeepsParallelLinesParallelAndSizesAtTheTarget) {
  // Parallel projection: moving a point along the view direction leaves its image unchanged,
  // and at the target the orthographic and the perspective view show the same extent.
  for (double az : {0.0, 35.0, 130.0}) {
    dg::render::Rotation r;
    r.azimuth_deg = az;
    r.elevation_deg = 20;
    dg::render::Camera persp = dg::render::fitCamera(r, 2.0, 1.5);
    dg::render::Camera ortho = dg::render::fitCamera(r, 2.0, 1.5, 1.0, 30, true);
    ASSERT_TRUE(ortho.orthographic);
    const Eigen::Matrix4f P = ortho.projection(1.5) * ortho.view();
    const Eigen::Vector3d toward_eye = r.worldToEye().row(2).transpose();
    auto ndc = [&](const Eigen::Matrix4f& M, const Eigen::Vector3d& p) {
      Eigen::Vector4f c = M * Eigen::Vector4f(float(p.x()), float(p.y()), float(p.z()), 1.0f);
      return Eigen::Vector2d(c.x() / c.w(), c.y() / c.w());
    };
    const Eigen::Vector3d p(0.7, -0.3, 0.4);
    EXPECT_LT((ndc(P, p) - ndc(P, p + 1.5 * toward_eye)).norm(), 1e-5);
    const Eigen::Matrix4f Q = persp.projection(1.5) * persp.view();
    EXPECT_GT((ndc(Q, p) - ndc(Q, p + 1.5 * toward_eye)).norm(), 1e-2);  // perspective does not
    // A point on the screen-right axis through the target lands at the same x in both.
    const Eigen::Vector3d right = r.worldToEye().row(0).transpose();
    EXPECT_NEAR(ndc(P, 1.2 * right).x(), ndc(Q, 1.2 * right).x(), 1e-5);
    // The fitted sphere lies inside the orthographic view volume.
    EXPECT_LT(std::abs(ndc(P, 2.0 * r.worldToEye().row(1).transpose()).y()), 1.0);
  }
}
