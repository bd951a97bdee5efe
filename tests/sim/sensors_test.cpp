#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "lpvimo/core/so3.hpp"
#include "lpvimo/sim/flow_simulator.hpp"
#include "lpvimo/sim/lidar_simulator.hpp"
#include "lpvimo/sim/magnetometer_simulator.hpp"
#include "lpvimo/sim/polarization_camera.hpp"
#include "lpvimo/sim/polarization_model.hpp"
#include "lpvimo/sim/scene_path.hpp"

namespace lpvimo {
namespace {

// Ground z = 0 and one wall whose face is the plane x = 10 m: surfaces known in closed form.
World wall_world() {
  World w;
  Material m;
  m.texture_contrast = 0.1;
  w.materials = {m};
  Primitive p;
  p.center = Eigen::Vector3d(10.5, 0, 5);
  p.half_extent = Eigen::Vector3d(0.5, 30, 5);
  w.primitives.push_back(p);
  w.finalize();
  return w;
}

ScenePath fast_turning_path(const World& w) {
  RigConfig rig;
  rig.speed_mps = 2.0;
  rig.static_s = 0.5;
  return ScenePath({{0, -6}, {4, -2}, {1, 3}, {5, 6}}, w, rig);
}

double surface_distance(const Eigen::Vector3d& p) {
  return std::min(std::abs(p.z()), std::abs(p.x() - 10.0));
}

// A LiDAR without range noise or random dropouts, and its mount on the rig.
LidarSimConfig noise_free_lidar() {
  LidarSimConfig cfg;
  cfg.range_noise_m = 0.0;
  cfg.random_dropout = 0.0;
  return cfg;
}
const SE3 kLidarMount(rotation_from_rpy(0.02, -0.01, -M_PI / 2), Eigen::Vector3d(0.1, 0, 0.3));

// The moving objects' cells are cached per thread and time; a World rebuilt at the same address
// (or another World there) must not see the previous one's pedestrians at the same time.
TEST(World, ARebuiltWorldDoesNotSeeThePreviousOnesMovingObjects) {
  std::optional<World> w;
  for (const double x : {5.0, 15.0}) {
    w.emplace();
    w->materials.resize(1);
    Primitive walker;
    walker.kind = Primitive::Kind::kCylinder;
    walker.radius_m = 0.3;
    walker.half_extent = {0.3, 0.3, 1.0};
    walker.center = {x, 0.0, 1.0};
    walker.moving = true;
    walker.walk_amplitude_m = 0.5;
    w->primitives.push_back(walker);
    Primitive box;
    box.kind = Primitive::Kind::kBox;
    box.center = {x + 20.0, 0.0, 1.0};  // a wider grid each time
    box.half_extent = {0.1, 0.1, 0.1};
    w->primitives.push_back(box);
    w->finalize();
    RayHit hit;
    ASSERT_TRUE(w->cast({0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, 100.0, 0.0, hit)) << x;
    EXPECT_NEAR(hit.t, x - 0.3, 1e-9) << "walker at x = " << x;
  }
}

TEST(LidarSimulator, DeskewedPointsLieOnTheSurfaces) {
  const World w = wall_world();
  const ScenePath path = fast_turning_path(w);
  const LidarSimulator lidar(noise_free_lidar());
  const SE3& T_b_l = kLidarMount;
  std::mt19937_64 rng(3);
  const TimeNs t0 = s_to_ns(2.0);
  LidarScanStats st;
  const LidarScan scan = lidar.sweep(w, path, T_b_l, t0, 0, rng, &st);
  ASSERT_GT(scan.points.size(), 5000u);
  EXPECT_EQ(st.returns, static_cast<int>(scan.points.size()));
  double worst_deskewed = 0.0, worst_naive = 0.0;
  const SE3 T_w_l0 = path.at(t0).T_w_b * T_b_l;
  for (const LidarPoint& pt : scan.points) {
    const Eigen::Vector3d p_l(pt.x, pt.y, pt.z);
    const SE3 T_w_l = path.at(t0 + s_to_ns(pt.time)).T_w_b * T_b_l;
    worst_deskewed = std::max(worst_deskewed, surface_distance(T_w_l * p_l));
    worst_naive = std::max(worst_naive, surface_distance(T_w_l0 * p_l));
    EXPECT_LT(pt.ring, 16);
    EXPECT_GE(pt.time, 0.0f);
    EXPECT_LT(pt.time, 0.1f);
  }
  EXPECT_LT(worst_deskewed, 1e-4);  // float storage of the points
  EXPECT_GT(worst_naive, 0.02);     // the motion distortion is really there (≥ 200× larger)
}

// Per-ring calibration residuals: the written point is the nominal beam times the range the
// head measured along the fired beam, plus the ring's range offset. Undoing both (the fired
// beam at the point's column, range − b_r) must land on a surface; the points as written do not.
TEST(LidarSimulator, RingResidualsBendTheWrittenPointsOffTheSurfaces) {
  const World w = wall_world();
  const ScenePath path = fast_turning_path(w);
  LidarSimConfig cfg = noise_free_lidar();
  const SE3& T_b_l = kLidarMount;
  const TimeNs t0 = s_to_ns(2.0);
  {
    std::mt19937_64 rng_a(3), rng_b(3);
    const LidarScan plain = LidarSimulator(cfg).sweep(w, path, T_b_l, t0, 0, rng_a);
    LidarSimConfig seeded = cfg;
    seeded.intrinsic_seed = 42;  // no σ: the seed changes nothing
    const LidarScan same = LidarSimulator(seeded).sweep(w, path, T_b_l, t0, 0, rng_b);
    ASSERT_EQ(plain.points.size(), same.points.size());
    for (std::size_t i = 0; i < plain.points.size(); ++i) {
      ASSERT_EQ(plain.points[i].x, same.points[i].x);
      ASSERT_EQ(plain.points[i].z, same.points[i].z);
    }
  }
  cfg.intrinsic_seed = 42;
  cfg.ring_elevation_error_deg = 0.1;
  cfg.ring_range_offset_m = 0.02;
  const LidarSimulator lidar(cfg);
  ASSERT_EQ(lidar.ring_elevation_error_rad().size(), 16u);
  double max_e = 0.0, max_b = 0.0;
  for (int r = 0; r < 16; ++r) {
    max_e = std::max(max_e, std::abs(lidar.ring_elevation_error_rad()[r]));
    max_b = std::max(max_b, std::abs(lidar.ring_range_offset_m()[r]));
  }
  EXPECT_GT(max_e, 0.1 * M_PI / 180.0 * 0.5);  // 16 draws of σ: the largest is above σ/2
  EXPECT_LT(max_e, 0.1 * M_PI / 180.0 * 5.0);
  EXPECT_GT(max_b, 0.01);
  EXPECT_LT(max_b, 0.1);
  std::mt19937_64 rng(3);
  const LidarScan scan = lidar.sweep(w, path, T_b_l, t0, 0, rng);
  ASSERT_GT(scan.points.size(), 5000u);
  double worst_undone = 0.0, worst_written = 0.0;
  for (const LidarPoint& pt : scan.points) {
    const Eigen::Vector3d p_l(pt.x, pt.y, pt.z);
    const SE3 T_w_l = path.at(t0 + s_to_ns(pt.time)).T_w_b * T_b_l;
    const int column = static_cast<int>(std::lround(pt.time * lidar.columns() * cfg.rate_hz));
    const double true_range = p_l.norm() - lidar.ring_range_offset_m()[pt.ring];
    const Eigen::Vector3d hit_l = true_range * lidar.fired_beam(pt.ring, column);
    worst_undone = std::max(worst_undone, surface_distance(T_w_l * hit_l));
    worst_written = std::max(worst_written, surface_distance(T_w_l * p_l));
    EXPECT_LT((p_l.normalized() - lidar.beam(pt.ring, column)).norm(), 1e-6);
  }
  EXPECT_LT(worst_undone, 1e-4);
  EXPECT_GT(worst_written, 0.01);
}

TEST(LidarSimulator, OpenGroundIsDegenerateHorizontally) {
  World w;
  w.materials = {Material{}};
  w.finalize();
  RigConfig rig;
  const ScenePath path({{0, 0}, {20, 0}}, w, rig);
  std::mt19937_64 rng(1);
  LidarScanStats st;
  LidarSimulator(LidarSimConfig{}).sweep(w, path, SE3(), s_to_ns(1.0), 0, rng, &st);
  EXPECT_GT(st.returns, 1000);
  EXPECT_LT(st.lambda_min_t_per_point, 1e-9);
  EXPECT_LT(std::abs(st.weakest_direction_w.z()), 1e-6);  // unobservable direction is horizontal
}

TEST(PolarizationModel, FresnelFormulasAtKnownAngles) {
  const double n = 1.5;
  EXPECT_NEAR(specular_dop(std::atan(n), n), 1.0, 1e-9);  // Brewster angle
  EXPECT_NEAR(specular_dop(0.0, n), 0.0, 1e-12);
  EXPECT_NEAR(diffuse_dop(0.0, n), 0.0, 1e-12);
  EXPECT_GT(diffuse_dop(80 * M_PI / 180, n), diffuse_dop(40 * M_PI / 180, n));
  EXPECT_NEAR(fresnel_reflectance(0.0, n), 0.04, 1e-12);  // ((n−1)/(n+1))²
  for (double aop : {-1.2, -0.3, 0.0, 0.7, 1.5}) {
    const Stokes s = Stokes::from(100.0, 0.37, aop);
    const Stokes r = stokes_from_intensities(
        polarizer_intensity(s, 0), polarizer_intensity(s, M_PI / 4),
        polarizer_intensity(s, M_PI / 2), polarizer_intensity(s, 3 * M_PI / 4));
    EXPECT_NEAR(r.s0, 100.0, 1e-9);
    EXPECT_NEAR(r.dop(), 0.37, 1e-12);
    EXPECT_NEAR(r.aop(), aop, 1e-12);
  }
}

TEST(PolarizationCamera, MosaicInvertsToTheRenderedDopAndAop) {
  const World w = wall_world();
  PolarizationCameraConfig cfg;
  cfg.width = 96;
  cfg.height = 64;
  cfg.noise = false;
  const PolarizationCamera cam(cfg);
  // Looking along +x at the wall and down at the ground: camera z = w x, x = −w y, y = −w z.
  Eigen::Matrix3d R_w_c;
  R_w_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SE3 T_w_c(R_w_c * rotation_from_rpy(-0.3, 0, 0), Eigen::Vector3d(2, 0, 1.2));
  std::mt19937_64 rng(1);
  PolarizationRender r;
  const ImageU8 mosaic = cam.capture(w, T_w_c, 0.0, rng, &r);
  int checked = 0;
  for (int j = 0; j < cfg.height / 2; ++j) {
    for (int i = 0; i < cfg.width / 2; ++i) {
      // Pattern [[90, 45], [135, 0]].
      const double i90 = mosaic.at(2 * i, 2 * j), i45 = mosaic.at(2 * i + 1, 2 * j),
                   i135 = mosaic.at(2 * i, 2 * j + 1), i0 = mosaic.at(2 * i + 1, 2 * j + 1);
      if (std::max({i0, i45, i90, i135}) >= 255 || r.s0.at(i, j) < 60) continue;
      const Stokes s = stokes_from_intensities(i0, i45, i90, i135);
      EXPECT_NEAR(s.s0, r.s0.at(i, j), 1.01);  // 4 × ½ DN rounding / 2
      EXPECT_NEAR(s.dop(), r.dop.at(i, j), 2.0 / r.s0.at(i, j) * 1.5);
      if (r.dop.at(i, j) > 0.1) {
        double d = s.aop() - r.aop.at(i, j);
        d = std::remainder(d, M_PI);
        EXPECT_NEAR(d, 0.0, 2.5 / (r.s0.at(i, j) * r.dop.at(i, j)));
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
  // The ground (diffuse, seen at ≈50° from its normal) is polarized, the wall seen frontally
  // (top centre, ≈7°) nearly not: ρ_d(50°) ≈ 0.03 against ρ_d(7°) ≈ 4e-4.
  EXPECT_GT(r.dop.at(cfg.width / 4, cfg.height / 2 - 1), 0.02);
  EXPECT_LT(r.dop.at(cfg.width / 4, 1), 0.002);
}

// Superpixels whose DoP read from the noise-free mosaic differs from the render's (the
// superpixel's mean Stokes vector) by more than 0.04; `n` receives the superpixel count.
int mosaic_dop_departures(bool pixel_rays, int& n) {
  const World w = wall_world();
  PolarizationCameraConfig cfg;
  cfg.width = 96;
  cfg.height = 64;
  cfg.noise = false;
  cfg.pixel_rays = pixel_rays;
  const PolarizationCamera cam(cfg);
  Eigen::Matrix3d R_w_c;
  R_w_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  // Pitched down to see the wall's foot, rolled by 0.15 rad about the optical axis so that the
  // edge runs across the superpixels.
  const SE3 T_w_c(R_w_c * rotation_from_rpy(-0.3, 0, 0) * rotation_from_rpy(0, 0, 0.15),
                  Eigen::Vector3d(2, 0, 1.2));
  std::mt19937_64 rng(1);
  PolarizationRender r;
  const ImageU8 mosaic = cam.capture(w, T_w_c, 0.0, rng, &r);
  int departures = 0;
  n = 0;
  for (int j = 0; j < cfg.height / 2; ++j) {
    for (int i = 0; i < cfg.width / 2; ++i) {
      const double i90 = mosaic.at(2 * i, 2 * j), i45 = mosaic.at(2 * i + 1, 2 * j),
                   i135 = mosaic.at(2 * i, 2 * j + 1), i0 = mosaic.at(2 * i + 1, 2 * j + 1);
      const double dop = stokes_from_intensities(i0, i45, i90, i135).dop();
      departures += std::abs(dop - r.dop.at(i, j)) > 0.04;
      ++n;
    }
  }
  return departures;
}

// With pixel_rays every polarizer pixel sees its own point. Where the wall meets the ground a
// superpixel's top pixels (90°, 45°) can see the wall and its bottom ones (135°, 0°) the ground,
// and the 20 % step in radiance reads as polarization neither surface has (the instantaneous-
// field-of-view error of a division-of-focal-plane sensor); with one ray per superpixel the
// mosaic inverts to the render everywhere (MosaicInvertsToTheRenderedDopAndAop).
TEST(PolarizationCamera, PixelRaysShowTheMosaicsFalsePolarizationAtEdges) {
  int n = 0;
  EXPECT_EQ(mosaic_dop_departures(false, n), 0);
  const int departures = mosaic_dop_departures(true, n);
  EXPECT_GE(departures, 20);      // along the edge (48 columns), and where texture is fine
  EXPECT_LT(departures, n / 10);  // elsewhere the four pixels see nearly the same
}

TEST(FlowSimulator, MatchesTheTrueSensorVelocityAndHeight) {
  World w;
  Material m;
  m.texture_contrast = 0.2;
  w.materials = {m};
  w.finalize();
  const ScenePath path = fast_turning_path(w);
  // Looking down (180° about x), turned 0.4 rad about its axis, below and ahead of the IMU.
  const SE3 T_b_f(so3_exp(Eigen::Vector3d(M_PI, 0, 0)) * rotation_from_rpy(0, 0, 0.4),
                  Eigen::Vector3d(0.1, -0.05, -0.3));
  FlowSimConfig cfg;
  cfg.velocity_noise_mps = 0.0;
  cfg.height_noise_m = 0.0;
  std::mt19937_64 rng(2);
  int n = 0;
  for (TimeNs t = s_to_ns(1.0); t < path.t_end_ns() - s_to_ns(1.0); t += s_to_ns(0.37)) {
    const Kinematics k = path.at(t);
    const auto f = simulate_flow(cfg, w, k, T_b_f, t, 0.0, rng);
    ASSERT_TRUE(f.has_value());
    // Independent: differentiate the sensor position numerically, express in the sensor frame.
    const TimeNs h = 100'000;
    const SE3 Tp = path.at(t + h).T_w_b * T_b_f, Tm = path.at(t - h).T_w_b * T_b_f;
    const Eigen::Vector3d v_w = (Tp.translation() - Tm.translation()) / (2 * ns_to_s(h));
    const SE3 T_w_f = k.T_w_b * T_b_f;
    const Eigen::Vector3d v_f = T_w_f.rotation().transpose() * v_w;
    EXPECT_NEAR(f->v_x_mps, v_f.x(), 1e-5);
    EXPECT_NEAR(f->v_y_mps, v_f.y(), 1e-5);
    // Height along the sensor axis over the plane z = 0.
    const double expected_h = T_w_f.translation().z() / -T_w_f.rotation()(2, 2);
    EXPECT_NEAR(f->height_m, expected_h, 1e-9);
    ++n;
  }
  EXPECT_GT(n, 5);
  // Angular mode: the separate range sensor reads the same distance, with its own noise.
  cfg.angular = true;
  double sum = 0.0, sum_sq = 0.0;
  const int readings = 400;
  for (int i = 0; i < readings; ++i) {
    double d = 0.0, range = 0.0;
    ASSERT_TRUE(simulate_flow(cfg, w, path.at(s_to_ns(2.0)), T_b_f, 0, 0.0, rng, &d, &range));
    sum += range - d;
    sum_sq += (range - d) * (range - d);
  }
  EXPECT_NEAR(sum / readings, 0.0, 4.0 * cfg.range_noise_m / std::sqrt(readings));
  EXPECT_NEAR(std::sqrt(sum_sq / readings), cfg.range_noise_m, 0.15 * cfg.range_noise_m);
  cfg.angular = false;
  // Poor texture: the module drops out.
  w.materials[0].texture_contrast = 0.0005;
  EXPECT_FALSE(simulate_flow(cfg, w, path.at(s_to_ns(2.0)), T_b_f, 0, 0.0, rng).has_value());
}

TEST(MagnetometerSimulator, EarthFieldSeenInTheSensorFrame) {
  World w;
  w.materials = {Material{}};
  w.disturbances.push_back({Eigen::Vector3d(5, 0, 1), 1.0, Eigen::Vector3d(0, 0, 30)});
  w.finalize();
  MagnetometerSimConfig cfg;
  cfg.noise_uT = 0.0;
  cfg.hard_iron_uT.setZero();
  cfg.soft_iron.setIdentity();
  std::mt19937_64 rng(1);
  const SE3 T_w_m(rotation_from_rpy(0.1, -0.2, 2.0), Eigen::Vector3d(-20, 3, 1));
  const MagSample s = simulate_magnetometer(cfg, w, T_w_m, 0, rng);
  EXPECT_NEAR(s.field_uT.norm(), cfg.field_uT, 1e-9);
  EXPECT_LT((T_w_m.rotation() * s.field_uT - cfg.earth_field_w()).norm(), 1e-9);
  EXPECT_NEAR(std::asin(-cfg.earth_field_w().z() / cfg.field_uT), 60.0 * M_PI / 180, 1e-12);
  // Near the disturbance the field differs by its amplitude.
  const MagSample near = simulate_magnetometer(
      cfg, w, SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(5, 0, 1)), 0, rng);
  EXPECT_NEAR((near.field_uT - cfg.earth_field_w()).norm(), 30.0, 1e-9);
}

}  // namespace
}  // namespace lpvimo

namespace lpvimo {
namespace {

TEST(World, RaysHitWalkingPedestriansWhereTheyAreAtThatTime) {
  World w;
  w.materials = {Material{}};
  Primitive p;
  p.kind = Primitive::Kind::kCylinder;
  p.radius_m = 0.25;
  p.half_extent = Eigen::Vector3d(0.25, 0.25, 0.85);
  p.center = Eigen::Vector3d(10, 0, 0.85);
  p.moving = true;
  p.walk_dir = Eigen::Vector3d::UnitY();
  p.walk_amplitude_m = 4.0;
  p.walk_period_s = 8.0;
  w.primitives.push_back(p);
  w.finalize();
  for (double t : {0.0, 1.0, 2.0, 3.3, 6.0}) {
    const Eigen::Vector3d c = w.primitives[0].center_at(t);
    const Eigen::Vector3d o(0, 0, 1.0), d = (Eigen::Vector3d(c.x(), c.y(), 1.0) - o).normalized();
    RayHit hit;
    ASSERT_TRUE(w.cast(o, d, 50.0, t, hit)) << t;
    EXPECT_EQ(hit.primitive, 0);
    EXPECT_NEAR(hit.t, (c - Eigen::Vector3d(0, 0, 0.85)).head<2>().norm() - 0.25, 1e-9);
    // Static queries ignore it; a ray through its position at another time misses it.
    EXPECT_FALSE(w.cast(o, d, 50.0, t, hit, false));
    // Half a period later (t + 4 s) it is mirrored about its centre line: off the ray unless y = 0.
    if (std::abs(c.y()) > 1.0) {
      EXPECT_FALSE(w.cast(o, d, 50.0, t + 4.0, hit));
    }
  }
}

}  // namespace
}  // namespace lpvimo
