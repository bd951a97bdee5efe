#include "lpvimo/sim/scenes.hpp"

#include <cmath>
#include <random>

#include "lpvimo/core/error.hpp"

namespace lpvimo {

namespace {
using Eigen::Vector2d;
using Eigen::Vector3d;

// Material indices, in the order make_materials() adds them.
enum Mat {
  kCourtFloor,
  kLinePaint,
  kTexturedWall,
  kPaintedWall,
  kSteel,
  kConcrete,
  kWood,
  kCloth,
  kRubber,
  kAsphalt,
  kCeiling,
  kPlainGray,
  kGrass,
  kPolished
};

// Low-texture materials are smooth coatings (no micro-normal roughness): uniform in intensity,
// their polarization follows the geometry alone. Material::panel_* (surface_panel.hpp) can lay
// them in panels of different coating index or tilt; the scenes leave that off because it lowers
// the quality-0.9 corner ratio of docs/scenes.md in every scene (measured there).
std::vector<Material> make_materials() {
  auto m = [](const char* name, double albedo, double contrast, double scale, double n, double spec,
              double rough, double refl, bool low) {
    Material x;
    x.name = name;
    x.albedo = albedo;
    x.texture_contrast = contrast;
    x.texture_scale_m = scale;
    x.refractive_index = n;
    x.specular = spec;
    x.normal_roughness = rough;
    x.lidar_reflectivity = refl;
    x.low_texture = low;
    return x;
  };
  return {
      m("court_floor", 0.35, 0.015, 0.4, 1.5, 0.15, 0.0, 0.35, true),
      m("line_paint", 0.85, 0.02, 0.2, 1.5, 0.10, 0.02, 0.8, false),
      m("textured_wall", 0.50, 0.35, 0.25, 1.5, 0.02, 0.05, 0.5, false),
      m("painted_wall", 0.36, 0.012, 0.5, 1.5, 0.08, 0.0, 0.45, true),
      m("steel", 0.30, 0.05, 0.2, 1.8, 0.45, 0.01, 0.9, false),
      m("concrete", 0.45, 0.25, 0.15, 1.55, 0.03, 0.06, 0.5, false),
      m("wood", 0.40, 0.30, 0.08, 1.5, 0.05, 0.04, 0.4, false),
      m("cloth", 0.25, 0.30, 0.06, 1.4, 0.02, 0.10, 0.3, false),
      m("rubber_track", 0.30, 0.02, 0.5, 1.5, 0.06, 0.0, 0.3, true),
      m("asphalt", 0.20, 0.40, 0.04, 1.6, 0.03, 0.08, 0.25, false),
      m("ceiling", 0.55, 0.20, 0.30, 1.55, 0.02, 0.05, 0.5, false),
      m("plain_gray", 0.35, 0.012, 0.4, 1.5, 0.15, 0.0, 0.4, true),
      m("grass_turf", 0.28, 0.03, 0.3, 1.45, 0.04, 0.0, 0.3, true),
      // Freshly coated court: almost no texture (the flow module drops out), glossy.
      m("polished_floor", 0.33, 0.0025, 0.5, 1.5, 0.2, 0.0, 0.35, true),
  };
}

struct Builder {
  World& w;
  void box(Vector3d c, Vector3d half, int mat, double yaw = 0.0, double pitch = 0.0) {
    Primitive p;
    p.kind = Primitive::Kind::kBox;
    p.center = c;
    p.half_extent = half;
    p.material = mat;
    p.yaw_rad = yaw;
    p.pitch_rad = pitch;
    w.primitives.push_back(p);
  }
  // An axis-aligned box from corner (x0, y0, z0) to (x1, y1, z1).
  void aabb(double x0, double y0, double z0, double x1, double y1, double z1, int mat) {
    box({(x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2},
        {(x1 - x0) / 2, (y1 - y0) / 2, (z1 - z0) / 2}, mat);
  }
  void cylinder(Vector2d c, double r, double height, int mat) {
    Primitive p;
    p.kind = Primitive::Kind::kCylinder;
    p.center = Vector3d(c.x(), c.y(), height / 2);
    p.radius_m = r;
    p.half_extent = Vector3d(r, r, height / 2);
    p.material = mat;
    w.primitives.push_back(p);
  }
  // A steel pole that also disturbs the magnetic field around it.
  void steel_pole(Vector2d c, double r, double height, double field_uT) {
    cylinder(c, r, height, kSteel);
    w.disturbances.push_back(
        {Vector3d(c.x(), c.y(), 1.0), 1.5, Vector3d(0.6, -0.4, 1.0) * field_uT});
  }
  // A ramp whose top rises linearly from (x0, ·, z0) to (x1, ·, z1) over y ∈ [y0, y1].
  void ramp_x(double x0, double x1, double y0, double y1, double z0, double z1, int mat) {
    const double len = std::hypot(x1 - x0, z1 - z0), alpha = std::atan2(z1 - z0, x1 - x0);
    const double th = 0.15;
    const Vector3d top_mid((x0 + x1) / 2, (y0 + y1) / 2, (z0 + z1) / 2);
    const Vector3d normal(-std::sin(alpha), 0, std::cos(alpha));
    box(top_mid - th * normal, {len / 2, (y1 - y0) / 2, th}, mat, 0.0, -alpha);
  }
  // Court lines: a rectangle outline and a centre line, 5 cm wide, 2 mm high.
  void court_lines(double x0, double y0, double x1, double y1, double z = 0.0) {
    const double hw = 0.025, h = 0.002;
    aabb(x0, y0, z, x1, y0 + 2 * hw, z + h, kLinePaint);
    aabb(x0, y1 - 2 * hw, z, x1, y1, z + h, kLinePaint);
    aabb(x0, y0, z, x0 + 2 * hw, y1, z + h, kLinePaint);
    aabb(x1 - 2 * hw, y0, z, x1, y1, z + h, kLinePaint);
    const double ym = (y0 + y1) / 2;
    aabb(x0, ym - hw, z, x1, ym + hw, z + h, kLinePaint);
  }
  // A building above: slab at `height` and a grid of concrete pillars (steel-reinforced).
  void building(double x0, double y0, double x1, double y1, double height, double pitch_m) {
    aabb(x0, y0, height, x1, y1, height + 0.5, kCeiling);
    for (double x = x0 + 0.5; x <= x1 - 0.4; x += pitch_m) {
      for (double y = y0 + 0.5; y <= y1 - 0.4; y += pitch_m) {
        aabb(x - 0.3, y - 0.3, 0, x + 0.3, y + 0.3, height, kConcrete);
        w.disturbances.push_back({Vector3d(x, y, 1.0), 1.2, Vector3d(-0.5, 0.8, -0.6) * 12.0});
      }
    }
  }
  // Pedestrians walking back and forth inside the x/y box; deterministic for `seed`.
  void pedestrians(int n, double x0, double y0, double x1, double y1, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1), ua(0, 2 * M_PI), amp(2.0, 6.0),
        per(8.0, 20.0);
    for (int i = 0; i < n; ++i) {
      Primitive p;
      p.kind = Primitive::Kind::kCylinder;
      p.radius_m = 0.22;
      p.half_extent = Vector3d(0.22, 0.22, 0.85);
      p.center = Vector3d(ux(rng), uy(rng), 0.85);
      p.material = kCloth;
      p.moving = true;
      const double a = ua(rng);
      p.walk_dir = Vector3d(std::cos(a), std::sin(a), 0);
      p.walk_amplitude_m = amp(rng);
      p.walk_period_s = per(rng) * p.walk_amplitude_m / 3.0;
      p.walk_phase_rad = ua(rng);
      w.primitives.push_back(p);
    }
  }
  void bench(double x, double y, double yaw, int mat) {
    box({x, y, 0.45}, {0.9, 0.2, 0.03}, mat, yaw);
    box({x, y, 0.21}, {0.8, 0.15, 0.21}, mat, yaw);
  }
};

// Zigzag legs between x = xa and x = xb, y rising by dy per leg.
void zigzag(std::vector<Vector2d>& wp, double xa, double xb, double y0, double dy, int legs) {
  for (int i = 0; i <= legs; ++i) wp.emplace_back(i % 2 ? xb : xa, y0 + i * dy);
}

// The small court under a building shared by scenes a, b and d: court 16 × 28 m, lines, the
// building slab at 4.5 m over its west part with pillars, a textured north wall and a painted
// (low-texture) west wall, benches, a few plain gray boxes on the floor.
void small_court(Builder& b, bool east_fence = true) {
  b.court_lines(0, 0, 16, 28);
  b.building(-6, -4, 9, 32, 4.5, 7.5);
  b.aabb(-7, -5, 0, -6.6, 33, 4.5, kPaintedWall);
  b.aabb(-7, 33, 0, 22, 33.4, 6.0, kTexturedWall);
  if (east_fence) b.aabb(22, -5, 0, 22.3, 33.4, 2.5, kTexturedWall);  // low wall on the east
  b.bench(-4, 6, 0.0, kWood);
  b.bench(-4, 16, 0.0, kWood);
  b.bench(19, 10, M_PI / 2, kWood);
  b.aabb(-3, 22, 0, -2, 24, 0.8, kPlainGray);
  b.aabb(17, 24, 0, 18.5, 25, 0.5, kPlainGray);
  b.aabb(3, 30, 0, 5, 31, 1.0, kPlainGray);
  b.steel_pole({-1, 14}, 0.08, 3.5, 25.0);
  b.steel_pole({17, 14}, 0.08, 3.5, 25.0);
}

Scene scene_a() {
  Scene s;
  s.id = 'a';
  s.paper_length_m = 166;
  s.description = "small court under a building, many zigzags, wheeled cart over a 0.3 m ramp hump";
  Builder b{s.world};
  small_court(b);
  // Ramp hump on the south side: up 6 → 9 m, flat to 12 m, down to 15 m, 0.3 m high.
  b.ramp_x(6, 9, -3.5, -0.5, 0.0, 0.3, kConcrete);
  b.aabb(9, -3.5, 0, 12, -0.5, 0.3, kConcrete);
  b.ramp_x(12, 15, -3.5, -0.5, 0.3, 0.0, kConcrete);
  s.waypoints = {{1, -2}, {16, -2}, {16, 1}};
  zigzag(s.waypoints, 15, 1, 2.5, 2.35, 10);
  s.rig.kind = RigConfig::Kind::kCart;
  s.rig.speed_mps = 1.0;
  s.rig.body_height_m = 0.9;
  return s;
}

Scene scene_b() {
  Scene s;
  s.id = 'b';
  s.paper_length_m = 144;
  s.description = "small court under a building with 16 walking pedestrians, hand-held";
  Builder b{s.world};
  small_court(b);
  b.pedestrians(16, 0, 0, 16, 28, 0xB0B);
  s.waypoints = {{1, 1},   {15, 1}, {15, 27}, {1, 27}, {1, 2},  {8, 8},
                 {15, 14}, {8, 20}, {1, 14},  {4, 5},  {14, 5}, {14, 10}};
  s.rig.kind = RigConfig::Kind::kHandHeld;
  s.rig.speed_mps = 1.1;
  s.rig.body_height_m = 1.2;
  return s;
}

Scene scene_c() {
  Scene s;
  s.id = 'c';
  s.paper_length_m = 233;
  s.description =
      "large court 40 × 80 m between two long side fences, open ends: degenerate along y in its "
      "middle; uniform floor (feature-sparse); wheeled cart";
  Builder b{s.world};
  b.court_lines(2, 5, 38, 75);
  b.aabb(-3, -20, 0, -2.7, 100, 3.0, kPaintedWall);
  b.aabb(42.7, -20, 0, 43, 100, 3.0, kPaintedWall);
  b.building(-2, -20, 43, -8, 5.0, 9.0);
  b.steel_pole({20, 40}, 0.1, 4.0, 30.0);
  b.aabb(14, 10, 0, 16, 11, 0.9, kPlainGray);
  b.aabb(25, 70, 0, 27, 71, 0.9, kPlainGray);
  s.waypoints = {{8, -12}, {8, 72}, {20, 72}, {20, 5}, {32, 5}, {32, 72}};
  s.rig.kind = RigConfig::Kind::kCart;
  s.rig.speed_mps = 1.2;
  s.rig.body_height_m = 0.9;
  return s;
}

Scene scene_d() {
  Scene s;
  s.id = 'd';
  s.paper_length_m = 256;
  s.description =
      "small court under a building plus a volleyball court on a 0.45 m terrace (three steps) "
      "behind a 0.12 m kerb, 26 pedestrians, hand-held";
  Builder b{s.world};
  small_court(b, false);
  // East wall with a gap (y 8..12) to a volleyball terrace x ∈ [25, 37], y ∈ [2, 22], 0.45 m up.
  b.aabb(22, -5, 0, 22.3, 8, 2.5, kTexturedWall);
  b.aabb(22, 12, 0, 22.3, 33.4, 2.5, kTexturedWall);
  b.aabb(22.3, 8, 0, 23.3, 12, 0.12, kConcrete);  // kerb
  for (int i = 0; i < 3; ++i) b.aabb(23.6 + 0.4 * i, 8, 0, 37, 12, 0.15 * (i + 1), kConcrete);
  b.aabb(25, 2, 0, 37, 22, 0.45, kRubber);
  b.court_lines(26, 3, 35, 21, 0.45);
  b.aabb(26, 11.98, 0.45, 35, 12.02, 2.9, kPlainGray);  // net as a thin panel
  b.steel_pole({25.8, 12}, 0.05, 2.9 + 0.45, 20.0);
  b.steel_pole({35.2, 12}, 0.05, 2.9 + 0.45, 20.0);
  b.aabb(37.3, -5, 0, 37.6, 30, 3.0, kTexturedWall);
  b.pedestrians(18, 0, 0, 16, 28, 0xD0D);
  b.pedestrians(8, 26, 3, 35, 21, 0xD0E);
  for (Primitive& p : s.world.primitives) {
    if (p.moving && p.center.x() > 24) p.center.z() += 0.45;
  }
  s.waypoints = {{1, 1},   {15, 1},  {15, 27}, {1, 27}, {1, 4},   {13, 4},  {13, 10},
                 {21, 10}, {30, 10}, {30, 4},  {34, 4}, {34, 20}, {27, 20}, {27, 14},
                 {30, 14}, {30, 10}, {20, 10}, {3, 10}, {3, 24},  {12, 24}, {12, 14},
                 {6, 14},  {6, 6},   {14, 6},  {14, 20}};
  s.rig.kind = RigConfig::Kind::kHandHeld;
  s.rig.speed_mps = 1.15;
  s.rig.body_height_m = 1.2;
  return s;
}

Scene scene_e() {
  Scene s;
  s.id = 'e';
  s.paper_length_m = 480;
  s.description =
      "open playground: turf field in a rubber track, a few poles, a climbing frame and a shed far "
      "apart; 0.1 m track kerbs and a 0.4 m mound; LiDAR-degenerate and feature-sparse; hand-held";
  Builder b{s.world};
  // The field (turf) inside a running track (rubber) with kerbs on both sides of the track.
  b.aabb(-5, -5, 0, 105, 75, 0.001, kRubber);
  b.aabb(8, 8, 0, 92, 62, 0.1, kGrass);  // infield raised 0.1 m: the inner kerb
  b.court_lines(20, 15, 80, 55, 0.1);
  // A gentle mound (0.4 m) on the field, crossed by the path.
  b.ramp_x(40, 46, 30, 36, 0.1, 0.5, kGrass);
  b.aabb(46, 30, 0, 50, 36, 0.5, kGrass);
  b.ramp_x(50, 56, 30, 36, 0.5, 0.1, kGrass);
  b.steel_pole({-12, -10}, 0.15, 8.0, 30.0);
  b.steel_pole({112, -10}, 0.15, 8.0, 30.0);
  b.steel_pole({112, 80}, 0.15, 8.0, 30.0);
  b.aabb(-30, 20, 0, -24, 30, 3.0, kTexturedWall);  // shed far west
  for (int i = 0; i < 4; ++i) b.aabb(118 + 1.2 * i, 30, 0, 118.15 + 1.2 * i, 34, 2.2, kSteel);
  b.bench(100, 40, M_PI / 2, kWood);
  s.waypoints = {{0, 0},   {100, 0}, {100, 70}, {0, 70},  {0, 5},
                 {25, 20}, {75, 20}, {75, 33},  {30, 33}, {30, 50}};
  s.rig.kind = RigConfig::Kind::kHandHeld;
  s.rig.speed_mps = 1.3;
  s.rig.body_height_m = 1.2;
  return s;
}
// Not one of the paper's scenes: a covered hall where every large surface is a smooth coating
// (painted walls, pillars, ceiling and boxes, a coated floor), the classic low-texture case of a
// visual front end (a plain corridor or sports hall). Intensity keeps only the shading between
// faces of different tilt and a few wooden benches and one notice board; the boxes, pillars,
// niches and steps are laid at different headings, so their faces differ in AoP and DoP.
Scene scene_f() {
  Scene s;
  s.id = 'f';
  s.paper_length_m = 0.0;
  s.description =
      "covered hall 30 × 20 m, every large surface a smooth coating (painted walls, pillars, "
      "ceiling, boxes; coated floor): the low-texture sequence of the polarized front end; "
      "hand-held";
  Builder b{s.world};
  b.aabb(-1, -1, 4.0, 31, 21, 4.4, kPaintedWall);  // ceiling
  b.aabb(-1.3, -1, 0, -1, 21, 4.0, kPaintedWall);  // west wall
  b.aabb(31, -1, 0, 31.3, 21, 4.0, kPaintedWall);  // east wall
  b.aabb(-1, -1.3, 0, 31, -1, 4.0, kPaintedWall);  // south wall
  b.aabb(-1, 21, 0, 31, 21.3, 4.0, kPaintedWall);  // north wall
  // Door niches and a service counter along the walls.
  for (double x : {4.0, 12.0, 20.0, 27.0}) b.aabb(x, 20.6, 0, x + 1.2, 21.0, 2.2, kPaintedWall);
  for (double y : {3.0, 14.0}) b.aabb(30.6, y, 0, 31.0, y + 1.0, 2.2, kPaintedWall);
  b.aabb(-1, 8, 0, 1.0, 13, 1.1, kPlainGray);
  // Square pillars on a 10 m grid.
  for (double x : {5.0, 15.0, 25.0}) {
    for (double y : {5.0, 15.0}) b.aabb(x - 0.3, y - 0.3, 0, x + 0.3, y + 0.3, 4.0, kPaintedWall);
  }
  // Plain boxes and crates, some turned, some stacked.
  b.box({2.5, 2.0, 0.4}, {0.6, 0.4, 0.4}, kPlainGray, 0.3);
  b.box({9.0, 3.5, 0.3}, {0.5, 0.5, 0.3}, kPlainGray, 0.8);
  b.box({9.0, 3.5, 0.8}, {0.3, 0.3, 0.2}, kPlainGray, 0.2);
  b.box({13.0, 9.0, 0.5}, {1.0, 0.4, 0.5}, kPlainGray, -0.4);
  b.box({16.5, 9.5, 0.35}, {0.7, 0.35, 0.35}, kPlainGray, 1.1);
  b.box({22.0, 9.5, 0.6}, {0.4, 0.4, 0.6}, kPlainGray, 0.5);
  b.box({25.5, 6.0, 0.25}, {0.8, 0.5, 0.25}, kPlainGray, -0.9);
  b.box({25.5, 6.0, 0.7}, {0.4, 0.4, 0.2}, kPlainGray, -0.3);
  b.box({7.0, 11.5, 0.45}, {0.45, 0.3, 0.45}, kPlainGray, 1.4);
  b.box({17.5, 17.5, 0.4}, {0.9, 0.4, 0.4}, kPlainGray, 0.15);
  b.box({3.0, 18.0, 0.3}, {0.5, 0.5, 0.3}, kPlainGray, -0.6);
  b.box({24.0, 18.0, 0.5}, {0.5, 0.35, 0.5}, kPlainGray, 0.7);
  // A stage with three steps along the east part of the north side.
  for (int i = 0; i < 3; ++i)
    b.aabb(21.0, 19.0 - 0.35 * i, 0, 30.6, 20.6, 0.5 - 0.15 * i, kPlainGray);
  // What texture there is: two benches and a notice board.
  b.bench(11.0, 19.8, 0.0, kWood);
  b.bench(0.2, 4.0, M_PI / 2, kWood);
  b.aabb(14.0, -1.0, 1.0, 16.0, -0.97, 2.0, kTexturedWall);
  s.waypoints = {{2, 0.5}, {28, 0.5}, {28, 12}, {18, 12},   {18, 6.5},  {11, 6.5}, {11, 16},
                 {3, 16},  {3, 10},   {8, 7},   {20, 16.5}, {28, 16.5}, {28, 2},   {5, 2}};
  s.rig.kind = RigConfig::Kind::kHandHeld;
  s.rig.speed_mps = 1.1;
  s.rig.body_height_m = 1.2;
  return s;
}
// Not in the paper either: the hall f flown by a multirotor like the EuRoC machine hall's MAV
// (about 1 m/s, tilt up to about 10°): take-off from the floor, cruise at 1.5 m with altitude
// and lateral waves and a yaw that swings ±0.6 rad about the path (up to 0.6 rad/s), roll and
// pitch from the acceleration. The visual-inertial case a ground path never gives.
Scene scene_g() {
  Scene s = scene_f();
  s.id = 'g';
  s.description =
      "the covered hall of f flown by a multirotor: take-off, 1.5 m cruise with altitude and "
      "lateral waves, yaw swinging about the path, tilt from the acceleration";
  s.rig = RigConfig{};
  s.rig.kind = RigConfig::Kind::kMultirotor;
  s.rig.speed_mps = 1.0;
  s.rig.body_height_m = 1.5;
  return s;
}
}  // namespace

Scene make_scene(char id) {
  Scene s;
  switch (id) {
    case 'a':
      s = scene_a();
      break;
    case 'b':
      s = scene_b();
      break;
    case 'c':
      s = scene_c();
      break;
    case 'd':
      s = scene_d();
      break;
    case 'e':
      s = scene_e();
      break;
    case 'f':
      s = scene_f();
      break;
    case 'g':
      s = scene_g();
      break;
    default:
      throw ConfigError(std::string("scene '") + id + "' unknown (a, b, c, d, e, f or g)");
  }
  s.world.materials = make_materials();
  s.world.ground_material = id == 'e' ? kRubber : (id == 'c' ? kPolished : kCourtFloor);
  s.world.finalize(2.0);
  return s;
}

}  // namespace lpvimo
