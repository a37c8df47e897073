#include "plant/plant_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "plant/plant_config.hpp"
#include "plant/rigid_body_inertia.hpp"
#include "plant/rotations.hpp"

namespace kurmet::plant {
namespace {

// Rotations from the thesis' D-H frames into frame B (derived in docs/ARCHITECTURE.md from
// Table 2.1 with the modified D-H convention): columns are the D-H axes expressed in B.
Eigen::Matrix3d BoomTwoDhInB() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, 0, 1);   // x: up when level
  r.col(1) = Eigen::Vector3d(-1, 0, 0);  // y: towards the pivot (Boom2 COM at y = -1 m)
  r.col(2) = Eigen::Vector3d(0, -1, 0);  // z: backwards
  return r;
}

Eigen::Matrix3d TorsoDhInB(double locked_pitch_rad) {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, 0, 1);   // x: up
  r.col(1) = Eigen::Vector3d(0, -1, 0);  // y: backwards
  r.col(2) = Eigen::Vector3d(1, 0, 0);   // z: along the boom, outward (hip axis)
  return r * RotZ(locked_pitch_rad);
}

/// Mass properties of a link given in its D-H frame, re-expressed in a frame where the D-H
/// frame has rotation R and origin o.
BodyInertia Express(const Eigen::Matrix3d& R, const Eigen::Vector3d& o, double mass,
                    const Vec3Param& com, const InertiaParam& inertia) {
  const Eigen::Vector3d c = ToVector(com);
  const Eigen::Matrix3d about_com = InertiaAboutCom(InertiaTensorAboutOrigin(inertia), mass, c);
  BodyInertia b;
  b.mass_kg = mass;
  b.com_m = o + R * c;
  b.inertia_about_com_kg_m2 = R * about_com * R.transpose();
  return b;
}

/// Two bodies rigidly joined, in a common frame.
BodyInertia Combine(const BodyInertia& a, const BodyInertia& b) {
  BodyInertia c;
  c.mass_kg = a.mass_kg + b.mass_kg;
  c.com_m = (a.mass_kg * a.com_m + b.mass_kg * b.com_m) / c.mass_kg;
  // The explicit return type matters: an Eigen expression returned by value would refer to
  // the lambda's local d after it has gone.
  auto shift = [&](const BodyInertia& x) -> Eigen::Matrix3d {
    const Eigen::Vector3d d = x.com_m - c.com_m;
    return x.inertia_about_com_kg_m2 +
           x.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  };
  c.inertia_about_com_kg_m2 = shift(a) + shift(b);
  return c;
}

}  // namespace

PlantModel BuildPlantModel(const PlantParameters& p) {
  PlantModel m;
  m.parameters = p;
  m.pivot_W_m = Eigen::Vector3d(0, 0, p.boom.pivot_height_m);

  // Boom + locked torso: one body in frame B.
  const BodyInertia boom = Express(BoomTwoDhInB(), Eigen::Vector3d::Zero(), p.boom.boom2.mass_kg,
                                   p.boom.boom2.com_m, p.boom.boom2.inertia_kg_m2);
  const Eigen::Matrix3d R_B_torso = TorsoDhInB(p.torso.locked_pitch_rad);
  const Eigen::Vector3d torso_origin_B(p.boom.pivot_to_torso_frame_m, 0, 0);
  const BodyInertia torso = Express(R_B_torso, torso_origin_B, p.torso.link.mass_kg,
                                    p.torso.link.com_m, p.torso.link.inertia_kg_m2);
  m.body[kBoomYaw] = BodyInertia{};  // Boom1 is massless (Table A.1)
  m.body[kBoomElevation] = Combine(boom, torso);
  m.boom_inertia_B = SpatialInertia::Of(m.body[kBoomElevation], Eigen::Matrix3d::Identity(),
                                        Eigen::Vector3d::Zero());

  // ZScrew: a fixed -pi turn about the hip axis so that zero link angles hang the legs
  // straight down (Table 2.1, Sec. 2.3.1).
  m.R_B_zscrew = R_B_torso * RotZ(-std::numbers::pi);
  const double zscrew_x = p.boom.pivot_to_torso_frame_m + p.legs.zscrew_offset_m;
  m.hip_x_B_m[kRightLeg] = zscrew_x - p.legs.hip_offset_m;
  m.hip_x_B_m[kLeftLeg] = zscrew_x + p.legs.hip_offset_m;
  m.torso_centre_radius_m = p.boom.pivot_to_torso_frame_m + 0.5 * p.torso.width_m;

  // Leg links are expressed in their own (D-H) frames.
  const Eigen::Matrix3d I3 = Eigen::Matrix3d::Identity();
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  m.body[kRightHip] =
      Express(I3, o, p.legs.thigh_mass_kg, p.legs.right_thigh_com_m, p.legs.thigh_inertia_kg_m2);
  m.body[kLeftHip] =
      Express(I3, o, p.legs.thigh_mass_kg, p.legs.left_thigh_com_m, p.legs.thigh_inertia_kg_m2);
  m.body[kRightKnee] =
      Express(I3, o, p.legs.shank.mass_kg, p.legs.shank.com_m, p.legs.shank.inertia_kg_m2);
  m.body[kLeftKnee] = m.body[kRightKnee];
  if ((m.R_B_zscrew.col(2) - Eigen::Vector3d::UnitX()).norm() > 1e-12) {
    throw std::logic_error("BuildPlantModel: the leg joint axes must lie along the boom (B x)");
  }
  for (int j = kRightHip; j < kNumJoints; ++j) {
    m.leg_inertia_about_com_B0[j] =
        m.R_B_zscrew * m.body[j].inertia_about_com_kg_m2 * m.R_B_zscrew.transpose();
    m.leg_com_B0[j] = m.R_B_zscrew * m.body[j].com_m;
  }

  // Hemispherical foot: contact points evenly on the arc in the shank x-y plane (Sec. 2.3.4),
  // the sphere's lowest point at the shank tip.
  const auto& foot = p.foot;
  m.foot_centre_x_m = p.legs.shank_length_m - foot.radius_m;
  for (int i = 0; i < foot.contact_points; ++i) {
    const double phi = foot.contact_points == 1
                           ? 0.0
                           : -foot.arc_half_angle_rad +
                                 2.0 * foot.arc_half_angle_rad * i / (foot.contact_points - 1);
    m.foot_points_shank_m.emplace_back(m.foot_centre_x_m + foot.radius_m * std::cos(phi),
                                       foot.radius_m * std::sin(phi), 0.0);
  }
  m.num_contact_points = kNumLegs * foot.contact_points;

  m.usea = MakeUseaConstants(p.usea, p.gearbox.ratio);
  m.gearbox = MakeGearboxConstants(p.gearbox);
  m.motor = MakeMotorConstants(p.motor, p.supply);
  return m;
}

PlantModel LoadPlantModel(const std::string& path, const std::vector<std::string>& overrides) {
  return BuildPlantModel(LoadPlantParameters(path, overrides));
}

}  // namespace kurmet::plant
