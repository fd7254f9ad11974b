// SPDX-License-Identifier: Apache-2.0
// Bench trajectories: the rotation stage on a slide against its definition and numeric derivatives, the
// Stewart-platform table and the ISO 9283 poses against the paper's numbers, repeated runs.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/so3.hpp"
#include "sim/trajectory.hpp"

using namespace fidpose;
using namespace fidpose;

namespace {

RotationSlideParams benchParams() {
  RotationSlideParams p;
  p.T_B_T0 = makePose(expSO3(Eigen::Vector3d(0.1, -0.2, 0.3)), Eigen::Vector3d(0.3, 0.1, 1.5));
  p.axis_B = Eigen::Vector3d(0.2, 1.0, 0.1);
  p.pivot_B = Eigen::Vector3d(0.25, 0.0, 1.4);
  p.rate_rad_s = 0.35;
  p.slide_B = Eigen::Vector3d(0.0, 0.0, -2.0);
  p.speed_m_s = 0.05;
  p.frame_rate_hz = 25.0;
  p.frames = 200;
  return p;
}

}  // namespace

TEST_CASE("a rotation on a slide starts at its pose and moves as its velocities say", "[sim][trajectory]") {
  const RotationSlideParams p = benchParams();
  std::vector<TrajectorySample> traj;
  REQUIRE(rotationWithSlide(p, &traj).ok());
  REQUIRE(traj.size() == 200);
  CHECK(traj[0].utime == 0);
  CHECK(traj[25].utime == 1000000);
  CHECK((traj[0].T_B_T.matrix() - p.T_B_T0.matrix()).norm() < 1e-15);
  const Eigen::Vector3d axis = p.axis_B.normalized();
  for (std::size_t k = 1; k + 1 < traj.size(); ++k) {
    const double t = static_cast<double>(k) / p.frame_rate_hz;
    // Rotation: the angle turned so far, about the axis.
    const Eigen::Vector3d turned = logSO3(traj[k].T_B_T.linear() * p.T_B_T0.linear().transpose());
    CHECK((turned - p.rate_rad_s * t * axis).norm() < 1e-12);
    // The distance to the moving axis is kept.
    const Eigen::Vector3d pivot = p.pivot_B + p.speed_m_s * t * p.slide_B.normalized();
    const Eigen::Vector3d arm = traj[k].T_B_T.translation() - pivot;
    const Eigen::Vector3d arm0 = p.T_B_T0.translation() - p.pivot_B;
    CHECK(std::abs(arm.norm() - arm0.norm()) < 1e-12);
    CHECK(std::abs(arm.dot(axis) - arm0.dot(axis)) < 1e-12);
    // Central differences of the samples agree with the reported velocities to O(dt^2).
    const double dt = 1.0 / p.frame_rate_hz;
    const Eigen::Vector3d v_num =
        (traj[k + 1].T_B_T.translation() - traj[k - 1].T_B_T.translation()) / (2 * dt);
    CHECK((v_num - traj[k].v_B).norm() < 2e-4 * traj[k].v_B.norm());
    const Eigen::Vector3d w_num =
        logSO3(traj[k + 1].T_B_T.linear() * traj[k - 1].T_B_T.linear().transpose()) / (2 * dt);
    CHECK((w_num - traj[k].w_B).norm() < 1e-12);
  }
}

TEST_CASE("sub-exposure poses follow the motion: a rotation on a slide extrapolates exactly",
          "[sim][trajectory]") {
  const RotationSlideParams p = benchParams();
  std::vector<TrajectorySample> traj;
  REQUIRE(rotationWithSlide(p, &traj).ok());
  const double dt = 1.0 / p.frame_rate_hz;
  for (std::size_t k : {0u, 17u, 150u}) {
    // The rotation centre is on the moving axis.
    const Eigen::Vector3d pivot = p.pivot_B + p.speed_m_s * (k * dt) * p.slide_B.normalized();
    CHECK((traj[k].rotation_centre_B - pivot).norm() < 1e-12);
    CHECK((poseAtOffset(traj[k], 0.0).matrix() - traj[k].T_B_T.matrix()).norm() < 1e-14);
    // Forward and backward by whole frames lands on the neighbouring samples.
    CHECK((poseAtOffset(traj[k], 3 * dt).matrix() - traj[k + 3].T_B_T.matrix()).norm() < 1e-12);
    if (k > 0) CHECK((poseAtOffset(traj[k], -dt).matrix() - traj[k - 1].T_B_T.matrix()).norm() < 1e-12);
  }
  // A held pose stays where it is.
  std::vector<TrajectorySample> table;
  REQUIRE(poseTableTrajectory({p.T_B_T0}, 2, 10.0, &table).ok());
  CHECK((table[0].rotation_centre_B - p.T_B_T0.translation()).norm() == 0.0);
  CHECK((poseAtOffset(table[1], 0.05).matrix() - p.T_B_T0.matrix()).norm() == 0.0);
}

TEST_CASE("a rotation on a slide refuses what it cannot sample", "[sim][trajectory]") {
  std::vector<TrajectorySample> traj(3);
  RotationSlideParams p = benchParams();
  p.frame_rate_hz = 0.0;
  CHECK(!rotationWithSlide(p, &traj).ok());
  p = benchParams();
  p.axis_B.setZero();
  const Status s = rotationWithSlide(p, &traj);
  CHECK(!s.ok());
  CHECK(std::string(s.detail).find("axis") != std::string::npos);
  p = benchParams();
  p.speed_m_s = NAN;
  CHECK(!rotationWithSlide(p, &traj).ok());
  p = benchParams();
  p.frames = -1;
  CHECK(!rotationWithSlide(p, &traj).ok());
  CHECK(traj.size() == 3);  // untouched
}

TEST_CASE("the Stewart-platform table: positions in metres, rotations Rz(gamma) Ry(beta) Rx(alpha)",
          "[sim][trajectory]") {
  const std::vector<Pose> poses = stewartPaperPoses();
  REQUIRE(poses.size() == 13);
  CHECK((poses[0].translation() - Eigen::Vector3d(-0.120, 0.120, 1.235)).norm() < 1e-15);
  CHECK((poses[2].translation() - Eigen::Vector3d(0.0, 0.0, 1.175)).norm() < 1e-15);
  CHECK(poses[0].linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  const double d = 5.0 * M_PI / 180.0;
  const Eigen::Matrix3d R13 =
      (Eigen::AngleAxisd(d, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(d, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(d, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  CHECK((poses[12].linear() - R13).norm() < 1e-14);
  // Pose 6 is alpha = -5 degrees alone: a rotation about x.
  CHECK((logSO3(poses[5].linear()) - Eigen::Vector3d(-d, 0, 0)).norm() < 1e-14);
}

TEST_CASE("ISO 9283 poses: the centre and a tenth of the diagonal in from the plane's corners",
          "[sim][trajectory]") {
  const Eigen::Vector3d centre(0.1, -0.2, 1.0);
  const Eigen::Vector3d size(0.4, 0.4, 0.4);
  const Eigen::Matrix3d R_box = expSO3(Eigen::Vector3d(0.0, 0.0, 0.4));
  const Eigen::Matrix3d R_T = expSO3(Eigen::Vector3d(0.2, 0.1, 0.0));
  const std::vector<Pose> poses = iso9283Poses(centre, size, R_box, R_T);
  REQUIRE(poses.size() == 5);
  CHECK((poses[0].translation() - centre).norm() < 1e-15);
  const double diagonal = size.norm();  // the measuring plane's diagonal is a space diagonal of the cube
  const Eigen::Vector3d normal = R_box * Eigen::Vector3d(1, 0, 1).normalized();  // of the plane x + z = 0
  const Eigen::Vector3d corners[4] = {{-1, 1, 1}, {-1, -1, 1}, {1, 1, -1}, {1, -1, -1}};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d corner = centre + R_box * (0.5 * corners[k].cwiseProduct(size));
    const Eigen::Vector3d p = poses[static_cast<std::size_t>(k + 1)].translation();
    CHECK(std::abs((p - corner).norm() - 0.1 * diagonal) < 1e-14);
    CHECK(std::abs((p - centre).dot(normal)) < 1e-14);  // in the measuring plane
    CHECK(poses[static_cast<std::size_t>(k + 1)].linear().isApprox(R_T, 1e-15));
  }
}

TEST_CASE("the Stewart-platform paper's poses 1-5 are the ISO 9283 poses of a 300 x 300 x 150 mm box",
          "[sim][trajectory]") {
  const std::vector<Pose> iso = iso9283Poses(Eigen::Vector3d(0, 0, 1.175), Eigen::Vector3d(0.3, 0.3, 0.15),
                                             Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity());
  const std::vector<Pose> table = stewartPaperPoses();
  // The paper numbers them corner, corner, centre, corner, corner.
  const int paper_index[5] = {2, 0, 1, 3, 4};
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    CHECK((iso[static_cast<std::size_t>(k)].translation() -
           table[static_cast<std::size_t>(paper_index[k])].translation())
              .norm() < 1e-12);
  }
}

TEST_CASE("a pose table held frame by frame, repeated in runs", "[sim][trajectory]") {
  const std::vector<Pose> poses = stewartPaperPoses();
  std::vector<TrajectorySample> once, runs;
  REQUIRE(poseTableTrajectory(poses, 10, 20.0, &once).ok());
  REQUIRE(once.size() == 130);
  CHECK(once[9].pose_index == 0);
  CHECK(once[10].pose_index == 1);
  CHECK(once[129].utime == 6450000);
  CHECK(once[50].v_B.norm() == 0.0);
  REQUIRE(repeatRuns(once, 3, 2.0, 20.0, &runs).ok());
  REQUIRE(runs.size() == 390);
  CHECK(runs[130].run == 1);
  CHECK(runs[130].utime == 6450000 + 50000 + 2000000);
  CHECK(runs[389].pose_index == 12);
  for (std::size_t i = 1; i < runs.size(); ++i) CHECK(runs[i].utime > runs[i - 1].utime);
  CHECK(!poseTableTrajectory({}, 10, 20.0, &once).ok());
  CHECK(!poseTableTrajectory(poses, 0, 20.0, &once).ok());
  CHECK(!repeatRuns(once, 0, 0.0, 20.0, &runs).ok());
  CHECK(!repeatRuns(once, 2, -1.0, 20.0, &runs).ok());
  CHECK(runs.size() == 390);  // untouched by the refusals
}
