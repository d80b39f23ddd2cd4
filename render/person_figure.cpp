#include "render/person_figure.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "common/rng.h"

namespace socnav::render {
namespace {

using Eigen::Affine3f;
using Eigen::AngleAxisf;
using Eigen::Vector3f;

// Skin, hair and bag colours are not person attributes (the annotator never names them); they
// are picked from small palettes by a hash of the person's id so a crowd does not look cloned.
constexpr std::array<sim::Rgb, 5> kSkin = {
    {{236, 192, 160}, {219, 168, 128}, {190, 132, 96}, {140, 92, 62}, {96, 64, 46}}};
constexpr std::array<sim::Rgb, 5> kHair = {
    {{28, 24, 22}, {64, 42, 26}, {112, 76, 44}, {176, 146, 96}, {130, 128, 124}}};
constexpr std::array<sim::Rgb, 4> kBag = {{{30, 30, 34}, {40, 52, 84}, {80, 84, 56}, {120, 40, 40}}};
constexpr sim::Rgb kShoe{36, 34, 32};

Affine3f translate(float x, float y, float z) {
  return Affine3f(Eigen::Translation3f(x, y, z));
}
Affine3f scale(float x, float y, float z) { return Affine3f(Eigen::Scaling(x, y, z)); }
// Rotation about the person's lateral (y) axis that swings a hanging limb forward by `a` rad.
Affine3f swing(float a) { return Affine3f(AngleAxisf(-a, Vector3f::UnitY())); }
Affine3f roll(float a) { return Affine3f(AngleAxisf(a, Vector3f::UnitX())); }

}  // namespace

float gait_amplitude(double speed) {
  return 0.45f * static_cast<float>(std::clamp(speed / 1.3, 0.0, 1.25));
}

FigureDetail detail_for_height(float pixels) {
  if (pixels > 110.0f) return FigureDetail::kFull;
  if (pixels > 35.0f) return FigureDetail::kMedium;
  return FigureDetail::kLow;
}

void append_figure(const sim::PersonState& person, const sim::PersonAttributes& attributes,
                   FigureDetail detail, std::vector<FigurePart>& out) {
  const float h = static_cast<float>(attributes.height);
  const float g = static_cast<float>(std::clamp(attributes.radius / 0.25, 0.8, 1.5));  // girth
  const std::uint64_t look = mix64(static_cast<std::uint64_t>(person.id) * 7919u + 17u);
  const sim::Rgb skin = kSkin[look % kSkin.size()];
  const sim::Rgb hair = kHair[(look >> 8) % kHair.size()];
  const sim::Rgb bag = kBag[(look >> 16) % kBag.size()];
  const bool full = detail == FigureDetail::kFull, low = detail == FigureDetail::kLow;
  const MeshKind limb = full ? MeshKind::kLimb : MeshKind::kLimbBox;
  const MeshKind round = full ? MeshKind::kSphere : MeshKind::kSphereLow;

  const Affine3f body = translate(static_cast<float>(person.position.x()),
                                  static_cast<float>(person.position.y()), 0.0f) *
                        Affine3f(AngleAxisf(static_cast<float>(person.heading), Vector3f::UnitZ()));
  auto add = [&](MeshKind mesh, const Affine3f& local, sim::Rgb colour) {
    out.push_back({mesh, body * local, colour});
  };

  const float amp = gait_amplitude(person.velocity.norm());
  const float phase = static_cast<float>(person.gait_phase);
  const float shoulder_z = 0.815f * h;
  const float depth = 0.068f * h * g, width = 0.115f * h * g;
  const float head_z = 0.925f * h;

  if (low) {  // one box per limb, swinging from hip and shoulder
    for (int side = -1; side <= 1; side += 2) {
      const float s = static_cast<float>(side);
      const float hip_angle = s * amp * std::sin(phase);
      add(MeshKind::kLimbBox,
          translate(0, s * 0.05f * h * g, 0.5f * h) * swing(hip_angle) *
              scale(0.04f * h * g, 0.04f * h * g, 0.5f * h),
          attributes.trousers);
      add(MeshKind::kLimbBox,
          translate(0, s * (width + 0.022f * h), shoulder_z - 0.015f * h) *
              swing(-0.8f * hip_angle) * scale(0.028f * h * g, 0.028f * h * g, 0.36f * h),
          attributes.shirt);
    }
    add(MeshKind::kLimbBox, translate(0, 0, shoulder_z + 0.02f * h) * scale(depth, width, 0.335f * h),
        attributes.shirt);
    add(MeshKind::kSphereLow, translate(0, 0, head_z) * scale(0.058f * h, 0.054f * h, 0.068f * h),
        skin);
    if (attributes.hat) {
      add(MeshKind::kBox, translate(0, 0, head_z + 0.05f * h) * scale(0.12f * h, 0.11f * h, 0.035f * h),
          attributes.hat_colour);
    }
    if (attributes.bag) {
      add(MeshKind::kBox,
          translate(-(depth + 0.045f * h), 0, 0.68f * h) * scale(0.09f * h, 0.17f * h * g, 0.2f * h),
          bag);
    }
    return;
  }

  // Legs: thigh and shin hang from the hip; the knee bends while the leg swings forward.
  const float hip_z = 0.50f * h, thigh = 0.235f * h, shin = 0.22f * h;
  for (int side = -1; side <= 1; side += 2) {
    const float s = static_cast<float>(side);  // +1 left, -1 right
    const float hip_angle = s * amp * std::sin(phase);
    const float knee = 1.1f * amp * std::max(0.0f, s * std::cos(phase)) + 0.05f;
    const Affine3f hip = translate(0, s * 0.05f * h * g, hip_z) * swing(hip_angle);
    add(limb, hip * scale(0.042f * h * g, 0.042f * h * g, thigh), attributes.trousers);
    const Affine3f knee_joint = hip * translate(0, 0, -thigh) * swing(-knee);
    add(limb, knee_joint * scale(0.033f * h * g, 0.033f * h * g, shin), attributes.trousers);
    // The shoe stays roughly level: undo most of the leg's rotation at the ankle.
    const Affine3f ankle = knee_joint * translate(0, 0, -shin) * swing(-(hip_angle - knee) * 0.8f);
    add(MeshKind::kBox,
        ankle * translate(0.045f * h, 0, -0.012f * h) * scale(0.15f * h, 0.058f * h, 0.045f * h),
        kShoe);
  }
  add(MeshKind::kBox, translate(0, 0, 0.505f * h) * scale(0.12f * h * g, 0.2f * h * g, 0.08f * h),
      attributes.trousers);

  // Torso: an elliptic cylinder from the shoulders down to the belt, rounded on top.
  add(MeshKind::kLimb, translate(0, 0, shoulder_z) * scale(depth, width, 0.305f * h),
      attributes.shirt);
  if (full) {
    add(MeshKind::kSphereLow, translate(0, 0, shoulder_z) * scale(depth, width, 0.035f * h),
        attributes.shirt);
  }

  // Arms swing opposite to the leg on the same side; elbows stay a little bent.
  for (int side = -1; side <= 1; side += 2) {
    const float s = static_cast<float>(side);
    const float arm_angle = -0.8f * s * amp * std::sin(phase);
    const Affine3f shoulder =
        translate(0, s * (width + 0.022f * h), shoulder_z - 0.015f * h) * roll(s * 0.07f) *
        swing(arm_angle);
    const float upper = 0.17f * h, fore = 0.15f * h;
    add(limb, shoulder * scale(0.03f * h * g, 0.03f * h * g, upper), attributes.shirt);
    const Affine3f elbow = shoulder * translate(0, 0, -upper) * swing(0.2f + 0.4f * amp);
    add(limb, elbow * scale(0.024f * h * g, 0.024f * h * g, fore), skin);
    if (full) {
      add(MeshKind::kSphereLow,
          elbow * translate(0, 0, -fore - 0.02f * h) * scale(0.026f * h, 0.022f * h, 0.032f * h),
          skin);
    }
  }

  // Neck, head (face forward: the hair sits behind and on top), cap or hair.
  add(limb, translate(0, 0, 0.87f * h) * scale(0.026f * h, 0.026f * h, 0.06f * h), skin);
  add(round, translate(0.004f * h, 0, head_z) * scale(0.058f * h, 0.052f * h, 0.066f * h), skin);
  add(round,
      translate(-0.014f * h, 0, head_z + 0.010f * h) * scale(0.058f * h, 0.055f * h, 0.060f * h),
      hair);
  if (attributes.hat) {
    add(MeshKind::kSphereLow,
        translate(-0.002f * h, 0, head_z + 0.036f * h) * scale(0.064f * h, 0.06f * h, 0.038f * h),
        attributes.hat_colour);
    add(MeshKind::kBox,
        translate(0.062f * h, 0, head_z + 0.03f * h) * scale(0.07f * h, 0.09f * h, 0.008f * h),
        attributes.hat_colour);
  }
  if (attributes.bag) {
    add(MeshKind::kBox,
        translate(-(depth + 0.045f * h), 0, 0.68f * h) * scale(0.09f * h, 0.17f * h * g, 0.2f * h),
        bag);
  }
}

}  // namespace socnav::render
