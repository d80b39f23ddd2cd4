#pragma once
// The robot's egocentric pinhole camera: where it sits, where it looks, and how it projects.
// World frame: x, y on the ground, z up (m). Camera frame: right, up, forward.
#include <Eigen/Core>

#include "scenarios/scenario.h"
#include "sim/core/types.h"

namespace socnav::render {

inline constexpr float kNearPlane = 0.05f;  // m
inline constexpr float kFarPlane = 200.0f;  // m

struct Camera {
  Eigen::Vector3f eye;      // m, world
  Eigen::Vector3f forward;  // unit, optical axis
  Eigen::Vector3f right;    // unit, image +x
  Eigen::Vector3f up;       // unit, image -y (rows go down)
  float tan_half_hfov = 1;  // tan(hfov / 2)
  float tan_half_vfov = 1;  // from the aspect ratio: square pixels
  int width = 384, height = 384;  // px

  // Column-major 4x4 matrices for OpenGL.
  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection() const;
  // World point -> pixel (x right, y down, continuous; pixel centres at +0.5); false when the
  // point is behind the camera.
  bool project(const Eigen::Vector3f& world, Eigen::Vector2f& pixel) const;
  // Camera-frame coordinates (right, up, forward) of a world point (m).
  Eigen::Vector3f to_camera(const Eigen::Vector3f& world) const;
};

// Camera mounted on the robot at `pose`, looking along its heading, pitched by spec.pitch.
Camera make_camera(const sim::Pose2& pose, const scenarios::CameraSpec& spec);

}  // namespace socnav::render
