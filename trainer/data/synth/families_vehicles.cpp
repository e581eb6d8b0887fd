// Cars, motorbikes and trains: long along p0, the nose towards -p0.
#include <algorithm>
#include <cmath>

#include "trainer/data/synth/family.h"

namespace ptn::data::synth {
namespace {

// Piecewise-linear interpolation through (t, value) keys sorted by t.
float curve(std::span<const Vec2> keys, float t) {
  if (t <= keys.front().x()) return keys.front().y();
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (t <= keys[i].x()) {
      const float f = (t - keys[i - 1].x()) / std::max(keys[i].x() - keys[i - 1].x(), 1e-6f);
      return keys[i - 1].y() + f * (keys[i].y() - keys[i - 1].y());
    }
  }
  return keys.back().y();
}

// A road wheel with its axle along p2: tyre, and a hub on the outer face (side +1 or -1).
void wheel(Mesh& m, const Vec3& c, float r, float w, float side, const Color& tyre, const Color& hub) {
  add(m, cylinder(c - Vec3(0, 0, w / 2), c + Vec3(0, 0, w / 2), r, 24, tyre));
  add(m, cylinder(c, c + Vec3(0, 0, side * (w / 2 + 0.005f)), r * 0.62f, 20, hub));
}

// A spoked-looking bike wheel: torus tyre, rim disc and axle.
void bike_wheel(Mesh& m, const Vec3& c, float r, float tyre_r, const Color& tyre, const Color& rim) {
  add(m, torus(c, Vec3::UnitZ(), r - tyre_r, tyre_r, tyre, 32, 10));
  add(m, cylinder(c - Vec3(0, 0, 0.012f), c + Vec3(0, 0, 0.012f), r - tyre_r * 1.6f, 24, rim));
  add(m, cylinder(c - Vec3(0, 0, 0.06f), c + Vec3(0, 0, 0.06f), 0.04f, 12, rim));
}

}  // namespace

Mesh car(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind =
      static_cast<int>(weighted(kind_rng, {0.3, 0.2, 0.2, 0.12, 0.1, 0.08}));  // sedan hatch suv sports pickup van
  Rng mat = s("material");
  const Color body = paint(mat), tyre = dark_grey(mat), hub = metal(mat);

  Rng dims = s("dimensions");
  const float lengths[6][2] = {{4.3f, 5.0f}, {3.7f, 4.3f}, {4.3f, 4.9f}, {4.0f, 4.6f}, {4.9f, 5.5f}, {4.5f, 5.2f}};
  const float length = uni(dims, lengths[kind][0], lengths[kind][1]);
  const float width = uni(dims, 1.7f, 1.95f);
  const bool tall = kind == 2 || kind == 4 || kind == 5;
  const float clear = tall ? uni(dims, 0.22f, 0.32f) : uni(dims, 0.13f, 0.2f);
  const float belt = kind == 3 ? uni(dims, 0.68f, 0.78f) : tall ? uni(dims, 1.0f, 1.12f) : uni(dims, 0.8f, 0.92f);
  const float roof = kind == 3   ? uni(dims, 1.12f, 1.28f)
                     : kind == 5 ? uni(dims, 1.8f, 2.0f)
                     : tall      ? uni(dims, 1.65f, 1.85f)
                                 : uni(dims, 1.38f, 1.5f);
  // Where the glass house starts and ends along the car (0 = nose, 1 = tail).
  const float cabins[6][4] = {{0.33f, 0.46f, 0.7f, 0.83f}, {0.3f, 0.43f, 0.84f, 0.96f},  {0.27f, 0.38f, 0.93f, 0.98f},
                              {0.4f, 0.55f, 0.66f, 0.88f}, {0.26f, 0.34f, 0.53f, 0.56f}, {0.1f, 0.22f, 0.97f, 0.99f}};
  float c[4];
  for (int k = 0; k < 4; ++k) c[k] = cabins[kind][k] + uni(dims, -0.02f, 0.02f);
  c[3] = std::min(c[3], 0.99f);

  // The lower body: a loft of rounded sections whose top follows the bonnet and boot.
  const Vec2 top_keys[] = {{0.0f, 0.5f}, {0.03f, 0.74f}, {c[0] * 0.5f, 0.9f},
                           {c[0], 1.0f}, {0.96f, 1.0f},  {1.0f, 0.8f}};
  const Vec2 width_keys[] = {{0.0f, 0.86f}, {0.06f, 0.97f}, {0.2f, 1.0f}, {0.9f, 1.0f}, {1.0f, 0.94f}};
  const float corner = uni(dims, 0.06f, 0.14f);
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k <= 24; ++k) {
    const float t = static_cast<float>(k) / 24.0f;
    const float bottom = clear + (t < 0.12f ? 0.1f * (0.12f - t) / 0.12f : t > 0.9f ? 0.08f * (t - 0.9f) / 0.1f : 0.0f);
    const float top = clear + (belt - clear) * curve(top_keys, t);
    const float hw = width / 2 * curve(width_keys, t);
    rings.push_back(ring_at(-length / 2 + length * t, Vec2(0, (top + bottom) / 2),
                            rounded_rect(hw, (top - bottom) / 2, corner, 3)));
  }
  add(m, loft(rings, body));

  // The glass house: a loft of trapezoids, thin at the windscreen base and the rear window base.
  auto house = [&](float t, float top, float shrink) {
    const float bw = width / 2 * 0.9f * shrink, tw = width / 2 * 0.72f * shrink;
    const std::vector<Vec2> o = {{-bw, belt - 0.05f}, {bw, belt - 0.05f}, {tw, top}, {-tw, top}};
    return ring_at(-length / 2 + length * t, Vec2::Zero(), o);
  };
  std::vector<std::vector<Vec3>> glass_rings = {house(c[0], belt + 0.02f, 1.0f), house(c[1], roof, 1.0f),
                                                house(c[2], roof, 1.0f), house(c[3], belt + 0.02f, 0.98f)};
  add(m, loft(glass_rings, glass()));
  // The roof in body colour, and pillars between the windows.
  const float xr0 = -length / 2 + length * c[1], xr1 = -length / 2 + length * c[2];
  add(m, box(Vec3((xr0 + xr1) / 2, roof + 0.01f, 0), Vec3((xr1 - xr0) / 2 + 0.02f, 0.025f, width / 2 * 0.72f + 0.01f),
             body));
  if (kind != 4 && xr1 - xr0 > 1.0f) {
    const float xp = (xr0 + xr1) / 2 - 0.1f;
    add_pair(m, box(Vec3(xp, (belt + roof) / 2, width / 2 * 0.81f), Vec3(0.05f, (roof - belt) / 2, 0.02f), body));
  }
  if (kind == 4) {  // the load bed of a pickup
    const float x0 = -length / 2 + length * (c[3] + 0.02f), x1 = length / 2 - 0.08f;
    add(m, box(Vec3((x0 + x1) / 2, belt - 0.02f, 0), Vec3((x1 - x0) / 2, 0.03f, width / 2 - 0.08f), tint(body, 0.25f)));
  }
  // Mirrors, lights.
  const float xm = -length / 2 + length * c[0] + 0.1f;
  add_pair(m, box(Vec3(xm, belt + 0.06f, width / 2 + 0.06f), Vec3(0.05f, 0.05f, 0.08f), body));
  const float nose_top = clear + (belt - clear) * 0.5f;
  add_pair(m, box(Vec3(-length / 2 + 0.02f, nose_top - 0.08f, width * 0.32f), Vec3(0.03f, 0.05f, 0.13f),
                  srgb(0.95f, 0.93f, 0.8f)));
  add_pair(m, box(Vec3(length / 2 - 0.02f, clear + (belt - clear) * 0.8f - 0.1f, width * 0.36f),
                  Vec3(0.03f, 0.05f, 0.12f), srgb(0.7f, 0.05f, 0.05f)));

  // Extras: bumpers, a boot spoiler, roof bars.
  Rng extras = s("extras");
  if (extras.chance(0.6)) {
    const Color trim = extras.chance(0.5) ? dark_grey(extras) : body;
    const float by = clear + 0.12f;
    add(m, box(Vec3(-length / 2 + 0.03f, by, 0), Vec3(0.08f, 0.08f, width / 2 * 0.9f), trim));
    add(m, box(Vec3(length / 2 - 0.03f, by, 0), Vec3(0.08f, 0.08f, width / 2 * 0.9f), trim));
  }
  if ((kind == 0 || kind == 3) && extras.chance(0.35)) {
    const float x = length / 2 - 0.15f, y = clear + (belt - clear) * 0.95f;
    add_pair(m, box(Vec3(x, y + 0.06f, width * 0.3f), Vec3(0.03f, 0.07f, 0.03f), body));
    add(m, box(Vec3(x, y + 0.14f, 0), Vec3(0.12f, 0.015f, width * 0.38f), body));
  }
  if ((kind == 1 || kind == 2 || kind == 5) && extras.chance(0.4)) {
    add_pair(m, box(Vec3((xr0 + xr1) / 2, roof + 0.06f, width * 0.3f), Vec3((xr1 - xr0) / 2 * 0.8f, 0.025f, 0.025f),
                    metal(extras)));
  }

  // Wheels.
  Rng wheel_rng = s("wheels");
  const float r = tall ? uni(wheel_rng, 0.36f, 0.42f) : uni(wheel_rng, 0.3f, 0.35f);
  const float tw = uni(wheel_rng, 0.18f, 0.26f);
  const float front = -length / 2 + uni(wheel_rng, 0.75f, 1.0f), rear = length / 2 - uni(wheel_rng, 0.7f, 1.05f);
  const float z = width / 2 - tw / 2 - 0.02f;
  for (const float x : {front, rear}) {
    wheel(m, Vec3(x, r, z), r, tw, 1.0f, tyre, hub);
    wheel(m, Vec3(x, r, -z), r, tw, -1.0f, tyre, hub);
  }
  return m;
}

Mesh motorbike(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.4, 0.35, 0.25}));  // standard, sport, cruiser
  Rng mat = s("material");
  const Color paint_color = paint(mat), chrome = metal(mat), tyre = dark_grey(mat), seat = leather(mat);
  const Color engine = mat.chance(0.5) ? metal(mat) : dark_grey(mat);

  Rng dims = s("dimensions");
  const float r = uni(dims, 0.29f, 0.34f), tyre_r = kind == 2 ? uni(dims, 0.06f, 0.08f) : uni(dims, 0.045f, 0.065f);
  const float base = kind == 2 ? uni(dims, 1.5f, 1.7f) : uni(dims, 1.3f, 1.5f);
  const float xf = -base / 2, xr = base / 2;
  bike_wheel(m, Vec3(xf, r, 0), r, tyre_r, tyre, chrome);
  bike_wheel(m, Vec3(xr, r, 0), r, tyre_r * 1.15f, tyre, chrome);

  // Steering head, forks, handlebar, headlight.
  const float rake = (kind == 2 ? uni(dims, 32.0f, 40.0f) : uni(dims, 22.0f, 28.0f)) * 3.14159265f / 180;
  const float head_y = kind == 2 ? uni(dims, 0.8f, 0.9f) : uni(dims, 0.85f, 0.98f);
  const Vec3 head(xf + (head_y - r) * std::tan(rake), head_y, 0);
  for (const float z : {-0.08f, 0.08f}) add(m, cylinder(Vec3(xf, r, z), head + Vec3(0, 0.05f, z), 0.02f, 10, chrome));
  const float bar_w = kind == 2 ? uni(dims, 0.38f, 0.45f) : uni(dims, 0.3f, 0.38f);
  const float bar_y = head_y + (kind == 1 ? 0.04f : kind == 2 ? 0.25f : 0.14f);
  const float bar_x = head.x() + (kind == 1 ? 0.05f : 0.12f);
  const std::vector<Vec3> bar = {Vec3(bar_x + 0.05f, bar_y, -bar_w), Vec3(bar_x, bar_y - 0.03f, -0.12f),
                                 Vec3(head.x() + 0.02f, head_y + 0.08f, 0), Vec3(bar_x, bar_y - 0.03f, 0.12f),
                                 Vec3(bar_x + 0.05f, bar_y, bar_w)};
  add(m, tube(fillet(bar, 0.05f, 3), 0.012f, 8, chrome));
  for (const float side : {-1.0f, 1.0f}) {
    add(m, cylinder(Vec3(bar_x + 0.05f, bar_y, side * (bar_w - 0.1f)),
                    Vec3(bar_x + 0.05f, bar_y, side * (bar_w + 0.01f)), 0.018f, 10, tyre));
  }
  add(m, cylinder(head + Vec3(-0.04f, -0.03f, 0), head + Vec3(-0.12f, -0.03f, 0), 0.08f, 16, chrome));
  add(m,
      cylinder(head + Vec3(-0.12f, -0.03f, 0), head + Vec3(-0.125f, -0.03f, 0), 0.065f, 16, srgb(0.95f, 0.93f, 0.8f)));

  // Frame, engine, tank, seat, exhaust, mudguards.
  const float pivot_x = xr - uni(dims, 0.5f, 0.6f);
  const Vec3 pivot(pivot_x, r + 0.08f, 0);
  add(m, tube(fillet(std::vector<Vec3>{head, Vec3(head.x() + 0.25f, 0.32f, 0), Vec3(pivot_x, 0.3f, 0), pivot}, 0.1f, 4),
              0.025f, 10, paint_color));
  for (const float z : {-0.09f, 0.09f}) add(m, beam(pivot + Vec3(0, 0, z), Vec3(xr, r, z), 0.018f, 0.03f, chrome));
  const float ex = (head.x() + pivot_x) / 2 + 0.05f;
  add(m, box(Vec3(ex, 0.42f, 0), Vec3(0.2f, 0.15f, 0.14f), engine));
  for (int k = 0; k < 2; ++k) {  // cylinders
    const float a = (kind == 2 ? 30.0f : 15.0f) * (k == 0 ? -1.0f : 1.0f) * 3.14159265f / 180;
    add(m, cylinder(Vec3(ex + 0.08f * (k == 0 ? -1.0f : 1.0f), 0.5f, 0),
                    Vec3(ex + 0.08f * (k == 0 ? -1.0f : 1.0f) + 0.25f * std::sin(a), 0.5f + 0.25f * std::cos(a), 0),
                    0.07f, 12, engine));
  }
  const float tank_y = head_y - (kind == 2 ? 0.06f : 0.02f);
  add(m, ellipsoid(Vec3(head.x() + 0.28f, tank_y, 0), Vec3(0.24f, 0.11f, 0.15f), paint_color, 20, 10));
  const float seat_y = kind == 2 ? uni(dims, 0.66f, 0.72f) : uni(dims, 0.8f, 0.88f);
  const float seat_x0 = head.x() + 0.48f, seat_x1 = xr - (kind == 2 ? 0.15f : 0.05f);
  add(m, rounded_box(Vec3((seat_x0 + seat_x1) / 2, seat_y, 0), Vec3((seat_x1 - seat_x0) / 2, 0.045f, 0.13f), 0.04f, 3,
                     seat));
  add(m, box(Vec3((seat_x0 + xr) / 2 + 0.05f, seat_y - 0.08f, 0), Vec3((xr - seat_x0) / 2, 0.04f, 0.1f), paint_color));
  add(m, tube(fillet(std::vector<Vec3>{Vec3(ex - 0.1f, 0.35f, 0.12f), Vec3(ex + 0.1f, 0.2f, 0.16f),
                                       Vec3(xr - 0.05f, 0.3f, 0.17f), Vec3(xr + 0.2f, 0.38f, 0.17f)},
                     0.1f, 4),
              0.035f, 12, chrome));
  add(m, tube(fillet(std::vector<Vec3>{Vec3(xf - r * 0.5f, r + r * 0.75f, 0), Vec3(xf, r + r + 0.06f, 0),
                                       Vec3(xf + r * 0.6f, r + r * 0.8f, 0)},
                     0.15f, 6),
              0.05f, 8, paint_color));
  add(m, tube(fillet(std::vector<Vec3>{Vec3(xr - r * 0.2f, r + r + 0.08f, 0), Vec3(xr + r * 0.6f, r + r * 0.85f, 0),
                                       Vec3(xr + r * 0.9f, r + r * 0.35f, 0)},
                     0.15f, 6),
              0.06f, 8, paint_color));
  add(m, box(Vec3(xr + r * 0.75f, r + r * 0.7f, 0), Vec3(0.02f, 0.03f, 0.06f), srgb(0.7f, 0.05f, 0.05f)));
  Rng extras = s("extras");
  if (kind != 1 && extras.chance(0.4)) {  // a touring screen
    add(m, box(head + Vec3(-0.1f, 0.25f, 0), Vec3(0.01f, 0.15f, 0.2f), rotation(Vec3::UnitZ(), -20.0f), glass()));
  }
  if (extras.chance(0.3)) {  // luggage: a top box, or panniers on cruisers
    if (kind == 2) {
      add_pair(m, rounded_box(Vec3(xr, r + 0.25f, 0.22f), Vec3(0.22f, 0.14f, 0.08f), 0.05f, 3, seat));
    } else {
      add(m, rounded_box(Vec3(xr + 0.05f, seat_y + 0.14f, 0), Vec3(0.18f, 0.14f, 0.18f), 0.05f, 3, dark_grey(extras)));
    }
  }
  if (kind == 1) {  // a fairing around the head, a screen above it
    add(m, ellipsoid(head + Vec3(-0.06f, -0.08f, 0), Vec3(0.26f, 0.22f, 0.2f), paint_color, 20, 10));
    add(m, ellipsoid(head + Vec3(0.02f, 0.13f, 0), Vec3(0.14f, 0.1f, 0.13f), glass(), 16, 8));
  }
  return m;
}

Mesh train(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.4, 0.35, 0.25}));  // diesel, high speed, steam
  Rng mat = s("material");
  const Color body = paint(mat), stripe = mat.chance(0.5) ? bright(mat) : pale(mat);
  const Color under = dark_grey(mat), wheels = metal(mat), window = glass();

  Rng dims = s("dimensions");
  const float width = uni(dims, 2.8f, 3.1f);
  const float floor = 1.1f, height = uni(dims, 3.8f, 4.3f);

  auto bogie = [&](float x) {
    add(m, box(Vec3(x, 0.75f, 0), Vec3(1.3f, 0.3f, width / 2 - 0.35f), under));
    for (const float dx : {-0.8f, 0.8f}) {
      for (const float z : {-0.75f, 0.75f}) {
        add(m, cylinder(Vec3(x + dx, 0.5f, z - 0.07f), Vec3(x + dx, 0.5f, z + 0.07f), 0.5f, 20, wheels));
      }
    }
  };

  if (kind == 2) {  // steam: boiler, chimney, cab, big driving wheels, a tender behind
    const float length = uni(dims, 11.0f, 14.0f), r = uni(dims, 0.75f, 0.9f);
    const float cab_x = length / 2 - uni(dims, 2.5f, 3.2f);
    add(m, box(Vec3(0, 1.25f, 0), Vec3(length / 2, 0.25f, width / 2 - 0.2f), under));
    add(m, cylinder(Vec3(-length / 2 + 0.5f, 1.5f + r, 0), Vec3(cab_x, 1.5f + r, 0), r, 24, body));
    add(m, cylinder(Vec3(-length / 2 + 0.3f, 1.5f + r, 0), Vec3(-length / 2 + 0.5f, 1.5f + r, 0), r * 0.9f, 24, under));
    add(m, frustum(Vec3(-length / 2 + 1.3f, 1.5f + 1.8f * r, 0), Vec3(-length / 2 + 1.3f, 2.1f + 2 * r, 0), 0.3f, 0.4f,
                   16, under));
    add(m, sphere(Vec3(-length / 2 + length * 0.45f, 1.5f + 2 * r, 0), 0.4f, body, 14, 8));
    add(m, box(Vec3(cab_x + 1.4f, 2.5f, 0), Vec3(1.4f, 1.1f, width / 2 - 0.1f), body));
    add(m, box(Vec3(cab_x + 1.4f, 3.65f, 0), Vec3(1.6f, 0.08f, width / 2), under));
    add_pair(m, box(Vec3(cab_x + 1.0f, 2.9f, width / 2 - 0.1f), Vec3(0.45f, 0.35f, 0.03f), window));
    const float big = uni(dims, 0.7f, 0.85f);
    for (int k = 0; k < 3; ++k) {
      const float x = -length / 2 + length * 0.4f + static_cast<float>(k) * (2 * big + 0.2f);
      add_pair(m, cylinder(Vec3(x, big, width / 2 - 0.45f), Vec3(x, big, width / 2 - 0.3f), big, 24, under));
    }
    add_pair(m, box(Vec3(-length / 2 + length * 0.4f + 2 * big + 0.2f, big, width / 2 - 0.25f),
                    Vec3(2 * big + 0.3f, 0.07f, 0.03f), wheels));
    for (const float x : {-length / 2 + 1.2f, -length / 2 + 2.4f}) {
      add_pair(m, cylinder(Vec3(x, 0.45f, width / 2 - 0.45f), Vec3(x, 0.45f, width / 2 - 0.3f), 0.45f, 16, under));
    }
    const std::vector<Vec2> plough = {
        {-length / 2 - 0.9f, 0.15f}, {-length / 2, 0.15f}, {-length / 2, 1.25f}, {-length / 2 - 0.2f, 1.25f}};
    add(m, extrusion(plough, -width / 2 + 0.3f, width / 2 - 0.3f, under));
    Rng tender = s("tender");
    if (tender.chance(0.6)) {
      const float tl = uni(tender, 6.0f, 8.0f), x0 = length / 2 + 0.5f;
      add(m, box(Vec3(x0 + tl / 2, 2.1f, 0), Vec3(tl / 2, 1.1f, width / 2 - 0.1f), body));
      bogie(x0 + tl * 0.25f);
      bogie(x0 + tl * 0.75f);
    }
    return m;
  }

  Rng units_rng = s("units");
  // Few and short units: a long train would be a sliver once scaled into the volume.
  const int units = units_rng.chance(0.25) ? 2 : 1;
  const float length = (kind == 0 ? uni(dims, 13.0f, 18.0f) : uni(dims, 15.0f, 21.0f)) * (units == 2 ? 0.6f : 1.0f);
  const float nose = kind == 1 ? uni(dims, 3.5f, 6.0f) : 0.0f;
  const float corner = uni(dims, 0.3f, 0.6f);
  const float band_y = uni(dims, 2.3f, 2.6f);
  for (int u = 0; u < units; ++u) {
    const float x0 = -length / 2 + static_cast<float>(u) * (length + 0.8f), x1 = x0 + length;
    const bool lead = u == 0;
    std::vector<std::vector<Vec3>> rings;
    const auto section = rounded_rect(width / 2, (height - floor) / 2, corner, 4);
    const float yc = (height + floor) / 2;
    if (lead && kind == 1) {  // a streamlined nose: sections shrink and sink towards the tip
      for (int k = 0; k <= 8; ++k) {
        const float f = static_cast<float>(k) / 8.0f;  // 0 at the tip
        const float g = std::sqrt(f);
        auto shrunk =
            rounded_rect(width / 2 * (0.35f + 0.65f * g), (height - floor) / 2 * (0.3f + 0.7f * f), corner, 4);
        const float y = floor + (height - floor) / 2 * (0.3f + 0.7f * f);
        rings.push_back(ring_at(x0 + nose * f, Vec2(0, y), shrunk));
      }
    } else {
      rings.push_back(ring_at(x0, Vec2(0, yc), section));
    }
    rings.push_back(ring_at(x1, Vec2(0, yc), section));
    add(m, loft(rings, body));
    // Window band and a coloured stripe along both sides, a window per door bay.
    const float wx0 = x0 + (lead ? std::max(nose, 3.0f) : 1.0f), wx1 = x1 - 1.0f;
    add_pair(m, box(Vec3((wx0 + wx1) / 2, band_y - 0.5f, width / 2), Vec3((wx1 - wx0) / 2, 0.1f, 0.02f), stripe));
    const int bays = static_cast<int>((wx1 - wx0) / 1.8f);
    for (int k = 0; k < bays; ++k) {
      const float x = wx0 + (wx1 - wx0) * (static_cast<float>(k) + 0.5f) / static_cast<float>(bays);
      add_pair(m, box(Vec3(x, band_y + 0.3f, width / 2), Vec3(0.65f, 0.4f, 0.03f), window));
    }
    bogie(x0 + length * 0.2f);
    bogie(x1 - length * 0.2f);
    add(m, box(Vec3((x0 + x1) / 2, floor + 0.05f, 0), Vec3(length / 2 - 2.0f, 0.25f, width / 2 - 0.3f), under));
    if (lead) {
      if (kind == 0) {  // a flat cab front: windscreen, lights
        add(m, box(Vec3(x0 - 0.01f, band_y + 0.4f, 0), Vec3(0.03f, 0.45f, width / 2 - 0.3f), window));
        add_pair(m, box(Vec3(x0 - 0.01f, floor + 0.5f, width / 2 - 0.45f), Vec3(0.03f, 0.15f, 0.2f),
                        srgb(0.95f, 0.93f, 0.8f)));
        add(m, box(Vec3(x0 - 0.15f, floor - 0.1f, 0), Vec3(0.15f, 0.3f, width / 2 - 0.2f), under));
      } else {  // a windscreen on the upper nose
        add(m, ellipsoid(Vec3(x0 + nose * 0.62f, floor + (height - floor) * 0.78f, 0),
                         Vec3(nose * 0.22f, 0.45f, width * 0.33f), window, 16, 8));
      }
    }
  }
  Rng roof = s("roof");
  if (kind == 1 || roof.chance(0.4)) {  // a pantograph on the leading unit's roof
    const float x = -length / 2 + length * 0.6f;
    add(m, box(Vec3(x, height + 0.1f, 0), Vec3(0.4f, 0.1f, 0.5f), under));
    add(m, beam(Vec3(x - 0.3f, height + 0.15f, 0), Vec3(x + 0.3f, height + 0.8f, 0), 0.04f, wheels));
    add(m, beam(Vec3(x + 0.3f, height + 0.8f, 0), Vec3(x - 0.2f, height + 1.3f, 0), 0.04f, wheels));
    add(m, box(Vec3(x - 0.2f, height + 1.32f, 0), Vec3(0.08f, 0.03f, 0.8f), wheels));
  }
  return m;
}

}  // namespace ptn::data::synth
