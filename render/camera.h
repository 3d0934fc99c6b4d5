#pragma once
// Per-view camera state (libigl's split: cameras apart from the object data). The real and the
// dual view share the rotation (rotating the object rotates its dual points the same way, since
// P' = n/d turns with n) and keep their own distance (zoom).
//
// Two rotation modes. Turntable (the default): azimuth and elevation about the origin, the world
// +y axis always upright on screen. Arcball (Shoemake 1992, with Bell's hyperbolic sheet outside
// the ball): a free orientation, kept as a unit quaternion; a drag turns the object about the
// screen-plane axis perpendicular to the drag, so any orientation, roll included, is reachable.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/dual_space.h"

namespace dg::render {

enum class RotationMode { turntable, arcball };

struct Rotation {
  double azimuth_deg = 35;    // turntable: about +y, from +z toward +x
  double elevation_deg = 22;  // turntable: above the x-z plane
  RotationMode mode = RotationMode::turntable;
  // Arcball: the rotation world → eye (unit; used only in arcball mode).
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  // The rotation world → eye: its rows are the screen's right and up axes and the direction
  // toward the eye, in the world (model) frame. Orthonormal, determinant +1.
  Eigen::Matrix3d worldToEye() const;
};

// The same view in `mode`. Turntable → arcball keeps the view exactly; arcball → turntable keeps
// the eye direction (azimuth and elevation of it, elevation clamped to ±89 degrees) and levels
// the roll. Returns `r` unchanged when it is already in `mode`.
Rotation withMode(const Rotation& r, RotationMode mode);

// The rotation (in eye coordinates) of an arcball drag from (x0, y0) to (x1, y1): positions
// relative to the ball's centre in units of its radius, x right, y up. Points inside the ball
// lie on the sphere, points beyond it on Bell's hyperbolic sheet z = 1/(2|p|); the rotation
// takes the first point's direction onto the second's, about their cross product (perpendicular
// to the drag, in the screen plane for a drag through the centre).
Eigen::Quaterniond arcballRotation(double x0, double y0, double x1, double y1);

// A left drag from pixel (x0, y0) to (x1, y1) of a view (origin its top left, y down) of
// width × height pixels (its centre is the arcball's). Turntable: 0.4 degree per pixel
// (azimuth from x, elevation from y, clamped to ±89); arcball: arcballRotation with the ball's
// radius 0.45 × min(width, height), composed in eye space.
Rotation orbit(const Rotation& r, double x0, double y0, double x1, double y1, double width, double height);

struct Camera {
  Rotation rotation;
  double distance = 5;      // eye to target, scene units
  double fov_y_deg = 30;
  Vec3 target = Vec3::Zero();
  double near_plane = 0.01, far_plane = 100;
  // Parallel projection: the view volume's half-height is distance · tan(fov_y / 2), the
  // perspective view's extent at the target, so switching keeps the object's size there.
  bool orthographic = false;

  Vec3 eye() const;
  Eigen::Matrix4f view() const;                   // world (model frame) → eye
  Eigen::Matrix4f projection(double aspect) const;  // eye → clip (OpenGL conventions)
};

// A camera that shows the sphere of `radius` about the origin whole in a viewport of `aspect`
// (width/height), with `zoom` > 1 moving closer. radius is clamped to a positive value.
// Orthographic or not, the sphere fits whole (its parallel outline is smaller than the
// perspective one from that distance).
Camera fitCamera(const Rotation& rotation, double radius, double aspect, double zoom = 1.0,
                 double fov_y_deg = 30, bool orthographic = false);

// Moves what `camera` shows by (fx, fy) × the visible half-width/half-height at the target
// (fx > 0: the scene moves right, fy > 0: down), e.g. to keep the object clear of the legend.
void shiftCamera(Camera& camera, double aspect, double fx, double fy);

}  // namespace dg::render
