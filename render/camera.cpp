#include "render/camera.h"

#include <Eigen/Geometry>
#include <cmath>

namespace socnav::render {

Camera make_camera(const sim::Pose2& pose, const scenarios::CameraSpec& spec) {
  Camera c;
  const float th = static_cast<float>(pose.theta), p = static_cast<float>(spec.pitch);
  c.eye = {static_cast<float>(pose.x), static_cast<float>(pose.y),
           static_cast<float>(spec.mount_height)};
  c.forward = {std::cos(th) * std::cos(p), std::sin(th) * std::cos(p), std::sin(p)};
  c.right = {std::sin(th), -std::cos(th), 0.0f};
  c.up = c.right.cross(c.forward);
  c.width = spec.image_width;
  c.height = spec.image_height;
  c.tan_half_hfov = static_cast<float>(std::tan(spec.hfov / 2));
  c.tan_half_vfov = c.tan_half_hfov * static_cast<float>(c.height) / static_cast<float>(c.width);
  return c;
}

Eigen::Vector3f Camera::to_camera(const Eigen::Vector3f& world) const {
  Eigen::Vector3f d = world - eye;
  return {d.dot(right), d.dot(up), d.dot(forward)};
}

Eigen::Matrix4f Camera::view() const {
  Eigen::Matrix4f v = Eigen::Matrix4f::Identity();
  v.block<1, 3>(0, 0) = right.transpose();
  v.block<1, 3>(1, 0) = up.transpose();
  v.block<1, 3>(2, 0) = -forward.transpose();
  v(0, 3) = -right.dot(eye);
  v(1, 3) = -up.dot(eye);
  v(2, 3) = forward.dot(eye);
  return v;
}

Eigen::Matrix4f Camera::projection() const {
  const float n = kNearPlane, f = kFarPlane;
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 1.0f / tan_half_hfov;
  p(1, 1) = 1.0f / tan_half_vfov;
  p(2, 2) = (f + n) / (n - f);
  p(2, 3) = 2.0f * f * n / (n - f);
  p(3, 2) = -1.0f;
  return p;
}

bool Camera::project(const Eigen::Vector3f& world, Eigen::Vector2f& pixel) const {
  Eigen::Vector3f c = to_camera(world);
  if (c.z() <= kNearPlane) return false;
  const float x_ndc = c.x() / (c.z() * tan_half_hfov), y_ndc = c.y() / (c.z() * tan_half_vfov);
  pixel = {0.5f * (x_ndc + 1.0f) * static_cast<float>(width),
           0.5f * (1.0f - y_ndc) * static_cast<float>(height)};
  return true;
}

}  // namespace socnav::render
