#include "render/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dg::render {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTurntableDegPerPixel = 0.4;
constexpr double kBallRadius = 0.45;  // × min(view width, height)

// The turntable's world → eye rotation. The screen's right axis s = (cos az, 0, −sin az) stays
// in the x-z plane (the world's +y upright on screen) for every elevation, ±90 included.
Eigen::Matrix3d turntable(double az_deg, double el_deg) {
  const double az = az_deg * kDeg, el = el_deg * kDeg;
  const Vec3 back(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));  // toward the eye
  const Vec3 s(std::cos(az), 0, -std::sin(az));
  const Vec3 u = back.cross(s);
  Eigen::Matrix3d m;
  m.row(0) = s.transpose();
  m.row(1) = u.transpose();
  m.row(2) = back.transpose();
  return m;
}

// A point of the view (relative to the ball's centre, in ball radii, y up) on the arcball:
// the sphere inside |p|² ≤ 1/2, Bell's hyperbolic sheet z = 1/(2|p|) beyond, normalized.
Vec3 onBall(double x, double y) {
  const double d2 = x * x + y * y;
  const double z = d2 <= 0.5 ? std::sqrt(1 - d2) : 0.5 / std::sqrt(d2);
  return Vec3(x, y, z).normalized();
}
}  // namespace

Eigen::Matrix3d Rotation::worldToEye() const {
  if (mode == RotationMode::arcball) {
    const double n = orientation.norm();
    if (std::isfinite(n) && n > 1e-12) return orientation.normalized().toRotationMatrix();
    return Eigen::Matrix3d::Identity();
  }
  return turntable(azimuth_deg, elevation_deg);
}

Rotation withMode(const Rotation& r, RotationMode mode) {
  if (r.mode == mode) return r;
  Rotation out = r;
  out.mode = mode;
  if (mode == RotationMode::arcball) {
    out.orientation = Eigen::Quaterniond(turntable(r.azimuth_deg, r.elevation_deg)).normalized();
    return out;
  }
  // Arcball → turntable: the eye direction's azimuth and elevation. Looking (nearly) straight
  // down or up the azimuth comes from the screen's up axis instead, which the turntable at
  // ±90 degrees elevation has as ∓(sin az, 0, cos az).
  const Eigen::Matrix3d m = r.worldToEye();
  const Vec3 back = m.row(2).transpose(), up = m.row(1).transpose();
  const double h = std::hypot(back.x(), back.z());
  double az = std::atan2(back.x(), back.z());
  if (h < 1e-6) {
    const double sign = back.y() > 0 ? -1 : 1;
    az = std::atan2(sign * up.x(), sign * up.z());
  }
  out.azimuth_deg = std::remainder(az / kDeg, 360.0);
  out.elevation_deg = std::clamp(std::atan2(back.y(), h) / kDeg, -89.0, 89.0);
  out.orientation = Eigen::Quaterniond::Identity();
  return out;
}

Eigen::Quaterniond arcballRotation(double x0, double y0, double x1, double y1) {
  if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1)))
    return Eigen::Quaterniond::Identity();
  const Vec3 a = onBall(x0, y0), b = onBall(x1, y1);
  // Both points on the front half (z > 0): never antiparallel, so the axis a × b is defined
  // (FromTwoVectors gives the identity when they coincide).
  return Eigen::Quaterniond::FromTwoVectors(a, b).normalized();
}

Rotation orbit(const Rotation& r, double x0, double y0, double x1, double y1, double width, double height) {
  Rotation out = r;
  if (r.mode == RotationMode::turntable) {
    out.azimuth_deg = std::remainder(r.azimuth_deg - kTurntableDegPerPixel * (x1 - x0), 360.0);
    out.elevation_deg = std::clamp(r.elevation_deg + kTurntableDegPerPixel * (y1 - y0), -89.0, 89.0);
    return out;
  }
  const double radius = kBallRadius * std::max(1.0, std::min(width, height));
  const double cx = 0.5 * width, cy = 0.5 * height;
  const Eigen::Quaterniond q = arcballRotation((x0 - cx) / radius, (cy - y0) / radius, (x1 - cx) / radius, (cy - y1) / radius);
  // Eye coordinates of a world point are R·v; turning them by q gives q·R.
  out.orientation = (q * r.orientation).normalized();
  return out;
}

Vec3 Camera::eye() const { return target + distance * rotation.worldToEye().row(2).transpose(); }

Eigen::Matrix4f Camera::view() const {
  const Eigen::Matrix3d r = rotation.worldToEye();
  const Vec3 e = eye();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = r;
  m.block<3, 1>(0, 3) = -r * e;
  return m.cast<float>();
}

Eigen::Matrix4f Camera::projection(double aspect) const {
  double t = 1.0 / std::tan(0.5 * fov_y_deg * kDeg);
  double n = near_plane, f = far_plane;
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  if (orthographic) {
    const double half_h = distance / t, half_w = half_h * aspect;
    p(0, 0) = 1 / half_w;
    p(1, 1) = 1 / half_h;
    p(2, 2) = -2 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1;
    return p.cast<float>();
  }
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2 * f * n / (n - f);
  p(3, 2) = -1;
  return p.cast<float>();
}

Camera fitCamera(const Rotation& rotation, double radius, double aspect, double zoom,
                 double fov_y_deg, bool orthographic) {
  Camera c;
  c.orthographic = orthographic;
  c.rotation = rotation;
  c.fov_y_deg = fov_y_deg;
  double r = std::isfinite(radius) && radius > 0 ? radius : 1.0;
  double half_v = 0.5 * fov_y_deg * kDeg;
  double half_h = std::atan(std::tan(half_v) * std::max(aspect, 1e-3));
  double half = std::min(half_v, half_h);
  c.distance = r / std::sin(half) * 1.04 / std::max(zoom, 1e-3);
  c.near_plane = std::max(c.distance - 3 * r, c.distance * 1e-3);
  c.far_plane = c.distance + 3 * r;
  return c;
}

void shiftCamera(Camera& c, double aspect, double fx, double fy) {
  const Eigen::Matrix4f v = c.view();
  const Vec3 right = v.block<1, 3>(0, 0).transpose().cast<double>();
  const Vec3 up = v.block<1, 3>(1, 0).transpose().cast<double>();
  const double half_h = c.distance * std::tan(0.5 * c.fov_y_deg * kDeg);
  const double half_w = half_h * aspect;
  // Moving the camera left makes the scene move right in the image.
  c.target += -fx * half_w * right + fy * half_h * up;
}

}  // namespace dg::render
