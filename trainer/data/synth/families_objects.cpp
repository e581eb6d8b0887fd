// Displays, loudspeakers, telephones and lamps; screens and drivers face -p0.
#include <algorithm>
#include <cmath>

#include "trainer/data/synth/family.h"

namespace ptn::data::synth {
namespace {

constexpr float kPi = 3.14159265f;

// A rounded rectangle of half sizes (hw, hh) in the (p2, p1) plane around (z, y).
std::vector<Vec2> front_outline(float z, float y, float hw, float hh, float r) {
  auto o = rounded_rect(hw, hh, r, r > 0 ? 3 : 0);
  for (auto& q : o) q += Vec2(z, y);
  return o;
}

// A loudspeaker driver on a front at x (facing -p0): surround, cone and dust cap.
void driver(Mesh& m, float x, float y, float z, float r, const Color& rim, const Color& cone) {
  add(m, cylinder(Vec3(x + 0.004f, y, z), Vec3(x - 0.006f, y, z), r, 24, rim));
  add(m, cylinder(Vec3(x - 0.005f, y, z), Vec3(x - 0.008f, y, z), r * 0.78f, 24, cone));
  add(m, ellipsoid(Vec3(x - 0.008f, y, z), Vec3(0.25f * r, 0.3f * r, 0.3f * r), tint(cone, 1.4f), 12, 6));
}

}  // namespace

Mesh display(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color shell = mat.chance(0.6) ? dark_grey(mat) : mat.chance(0.5) ? metal(mat) : pale(mat);
  const Color glass_color = screen();

  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.45, 0.35, 0.2}));  // monitor, television, tube monitor
  Rng dims = s("dimensions");
  const float aspect = kind == 2          ? 4.0f / 3.0f
                       : dims.chance(0.6) ? 16.0f / 9.0f
                       : dims.chance(0.5) ? 1.6f
                                          : 4.0f / 3.0f;
  const float width = kind == 0 ? uni(dims, 0.45f, 0.7f) : kind == 1 ? uni(dims, 0.8f, 1.4f) : uni(dims, 0.33f, 0.45f);
  const float screen_h = width / aspect;
  const float bezel = uni(dims, 0.006f, 0.03f) * (kind == 2 ? 2.0f : 1.0f);
  const float chin = kind == 0 && dims.chance(0.25) ? uni(dims, 0.04f, 0.09f) : 0.0f;
  const float thick = kind == 2 ? uni(dims, 0.04f, 0.07f) : uni(dims, 0.012f, 0.045f);
  const float panel_w = width / 2 + bezel, panel_h = screen_h / 2 + bezel + chin / 2;

  Rng stand = s("stand");
  float centre = 0;  // height of the panel's centre
  if (kind == 0) {
    centre = uni(stand, 0.09f, 0.2f) + panel_h;
    const float neck_x = thick / 2 + uni(stand, 0.01f, 0.04f);
    const float tilt = uni(stand, 0.0f, 0.06f);
    add(m,
        beam(Vec3(neck_x + 0.02f + tilt, 0.01f, 0), Vec3(neck_x, centre, 0), uni(stand, 0.02f, 0.05f), 0.012f, shell));
    const auto foot = stand.chance(0.5) ? ellipse(uni(stand, 0.09f, 0.13f), uni(stand, 0.1f, 0.16f), 32)
                                        : rounded_rect(uni(stand, 0.08f, 0.12f), uni(stand, 0.1f, 0.16f), 0.02f, 3);
    std::vector<Vec2> moved;
    for (const auto& q : foot) moved.emplace_back(q.x() + neck_x, q.y());
    add(m, plate(moved, 0, 0.015f, shell));
  } else if (kind == 1) {
    const float lift = uni(stand, 0.05f, 0.12f);
    centre = lift + panel_h;
    if (stand.chance(0.5)) {  // two feet near the ends
      const float z = panel_w * uni(stand, 0.6f, 0.85f);
      for (const float side : {-1.0f, 1.0f}) {
        add(m, beam(Vec3(0, lift + 0.05f, side * z), Vec3(-0.06f, 0, side * (z + 0.03f)), 0.03f, 0.008f, shell));
        add(m, beam(Vec3(0, lift + 0.05f, side * z), Vec3(0.1f, 0, side * (z + 0.03f)), 0.03f, 0.008f, shell));
      }
    } else {  // a pedestal
      add(m, box(Vec3(thick, (lift + 0.02f) / 2, 0), Vec3(0.02f, (lift + 0.02f) / 2, 0.05f), shell));
      add(m, plate(rounded_rect(0.12f, panel_w * 0.35f, 0.02f, 3), 0, 0.015f, shell));
    }
  } else {
    centre = 0.02f + panel_h;
    add(m, plate(rounded_rect(0.14f, width * 0.35f, 0.02f, 3), 0, 0.02f, shell));
    // The tube: a loft tapering backwards from the bezel.
    const float deep = uni(stand, 0.3f, 0.42f);
    std::vector<std::vector<Vec3>> rings;
    rings.push_back(ring_at(thick / 2, Vec2(0, centre), front_outline(0, 0, panel_w * 0.95f, panel_h * 0.95f, 0.02f)));
    rings.push_back(ring_at(deep * 0.4f, Vec2(0, centre), front_outline(0, 0, panel_w * 0.8f, panel_h * 0.8f, 0.03f)));
    rings.push_back(
        ring_at(deep, Vec2(0, centre + 0.02f), front_outline(0, 0, panel_w * 0.45f, panel_h * 0.45f, 0.03f)));
    add(m, loft(rings, shell));
  }
  add(m, panel(front_outline(0, centre, panel_w, panel_h, kind == 2 ? 0.02f : 0.004f), -thick / 2, thick / 2, shell));
  add(m, panel(front_outline(0, centre + chin / 2, width / 2, screen_h / 2, 0.0f), -thick / 2 - 0.002f,
               -thick / 2 + 0.001f, glass_color));
  Rng back = s("back");
  if (kind != 2 && back.chance(0.6)) {  // electronics bulge behind the panel
    const float d = uni(back, 0.01f, 0.05f);
    add(m, panel(front_outline(0, centre, panel_w * uni(back, 0.4f, 0.8f), panel_h * uni(back, 0.4f, 0.7f), 0.02f),
                 thick / 2 - 0.001f, thick / 2 + d, shell));
  }
  return m;
}

Mesh loudspeaker(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color cabinet = mat.chance(0.45) ? wood(mat) : mat.chance(0.6) ? dark_grey(mat) : plastic(mat);
  const Color rim = dark_grey(mat);
  const Color cone = mat.chance(0.7) ? dark_grey(mat) : metal(mat);

  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.35, 0.3, 0.15, 0.2}));  // tower, bookshelf, sub, cylinder
  Rng dims = s("dimensions");
  if (kind == 3) {
    const float r = uni(dims, 0.05f, 0.1f), h = uni(dims, 0.14f, 0.3f), round = uni(dims, 0.005f, r * 0.5f);
    std::vector<Vec2> profile = {{0, 0}, {r * 0.92f, 0}, {r, 0.01f}};
    for (int k = 0; k <= 4; ++k) {
      const float a = kPi / 2 * static_cast<float>(k) / 4;
      profile.emplace_back(r - round + round * std::cos(a), h - round + round * std::sin(a));
    }
    profile.emplace_back(0, h);
    const Color cloth = fabric(mat);
    add(m, lathe(profile, Vec3::Zero(), 32, cloth));
    add(m, cylinder(Vec3(0, h - 0.004f, 0), Vec3(0, h + 0.004f, 0), (r - round) * 0.8f, 32, cabinet));
    add(m, cylinder(Vec3(-r + 0.004f, 0.3f * h, 0), Vec3(-r - 0.003f, 0.3f * h, 0), 0.012f, 12, cabinet));  // the logo
    return m;
  }
  float width = 0, depth = 0, height = 0;
  if (kind == 0) {
    width = uni(dims, 0.18f, 0.3f);
    depth = uni(dims, 0.25f, 0.4f);
    height = uni(dims, 0.8f, 1.15f);
  } else if (kind == 1) {
    width = uni(dims, 0.15f, 0.25f);
    depth = uni(dims, 0.18f, 0.3f);
    height = uni(dims, 0.25f, 0.4f);
  } else {
    width = depth = height = uni(dims, 0.3f, 0.45f);
  }

  Rng stand = s("stand");
  float bottom = 0;
  if (kind == 1 && stand.chance(0.4)) {
    bottom = uni(stand, 0.5f, 0.7f);
    const Color metal_color = metal(stand);
    add(m, box(Vec3(0, 0.01f, 0), Vec3(depth / 2 - 0.01f, 0.01f, width / 2 + 0.03f), metal_color));
    add(m, box(Vec3(0, bottom / 2, 0), Vec3(0.03f, bottom / 2, 0.03f), metal_color));
    add(m, box(Vec3(0, bottom - 0.01f, 0), Vec3(depth / 2, 0.01f, width / 2), metal_color));
  } else if (kind != 1 && stand.chance(0.6)) {
    bottom = uni(stand, 0.02f, 0.05f);
    for (const float x : {-depth / 2 + 0.03f, depth / 2 - 0.03f}) {
      add_pair(m, frustum(Vec3(x, bottom, width / 2 - 0.03f), Vec3(x, 0, width / 2 - 0.03f), 0.015f, 0.005f, 10, rim));
    }
  }
  const float round = kind == 2 ? 0.01f : uni(dims, 0.0f, 0.03f);
  add(m, rounded_box(Vec3(0, bottom + height / 2, 0), Vec3(depth / 2, height / 2, width / 2), round, 2, cabinet));

  const float x = -depth / 2;
  Rng front = s("front");
  if (front.chance(0.25)) {  // a grille cloth hides the drivers
    add(m, panel(front_outline(0, bottom + height / 2, width / 2 - 0.005f, height / 2 - 0.005f, 0.005f), x - 0.012f,
                 x + 0.001f, dark_grey(front)));
    return m;
  }
  if (kind == 2) {
    driver(m, x, bottom + height / 2, 0, width * 0.4f, rim, cone);
    return m;
  }
  // A tweeter near the top, then as many woofers as fit below it.
  const float tweeter_r = std::min(0.025f, width * 0.15f);
  const float tweeter_y = bottom + height - std::max(0.04f, width * 0.25f);
  driver(m, x, tweeter_y, 0, tweeter_r, rim, metal(front));
  const int woofers = kind == 0 ? 1 + static_cast<int>(front.below(3)) : 1;
  const float room = tweeter_y - tweeter_r - 0.01f - (bottom + 0.02f);
  const float woofer = std::min(width * uni(front, 0.36f, 0.44f), room / (2.2f * static_cast<float>(woofers)));
  for (int k = 0; k < woofers; ++k) {
    const float y = tweeter_y - tweeter_r - 0.01f - woofer * (1.1f + 2.2f * static_cast<float>(k));
    driver(m, x, y, 0, woofer, rim, cone);
  }
  if (kind == 0 && woofers == 1 && front.chance(0.5)) {  // a bass port below the woofer
    add(m, cylinder(Vec3(x + 0.002f, bottom + 0.09f * height, 0), Vec3(x - 0.004f, bottom + 0.09f * height, 0),
                    width * 0.1f, 16, rim));
  }
  return m;
}

Mesh telephone(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color body = mat.chance(0.5) ? dark_grey(mat) : mat.chance(0.5) ? metal(mat) : plastic(mat);
  const Color keys = mat.chance(0.5) ? pale(mat) : metal(mat);

  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.55, 0.2, 0.25}));  // smartphone, keypad phone, desk phone
  Rng dims = s("dimensions");
  if (kind <= 1) {
    const bool smart = kind == 0;
    const float w = smart ? uni(dims, 0.064f, 0.08f) : uni(dims, 0.044f, 0.055f);
    const float h = smart ? uni(dims, 0.13f, 0.165f) : uni(dims, 0.1f, 0.13f);
    const float t = smart ? uni(dims, 0.007f, 0.011f) : uni(dims, 0.013f, 0.02f);
    const float r = smart ? uni(dims, 0.005f, 0.012f) : uni(dims, 0.004f, 0.015f);
    add(m, panel(front_outline(0, h / 2, w / 2, h / 2, r), -t / 2, t / 2, body));
    const float x0 = -t / 2 - 0.0008f, x1 = -t / 2 + 0.0004f;
    if (smart) {
      const float margin = uni(dims, 0.002f, 0.006f);
      add(m, panel(front_outline(0, h / 2, w / 2 - margin, h / 2 - margin * uni(dims, 1.0f, 2.5f), r * 0.8f), x0, x1,
                   screen()));
      Rng cam = s("camera");
      const float cx = t / 2, lens = uni(cam, 0.004f, 0.007f);
      const int lenses = 1 + static_cast<int>(cam.below(3));
      for (int k = 0; k < lenses; ++k) {
        const Vec3 c(cx, h - 0.012f - 2.4f * lens * static_cast<float>(k), w / 2 - 0.012f);
        add(m, cylinder(c - Vec3(0.001f, 0, 0), c + Vec3(0.0015f, 0, 0), lens, 16, dark_grey(cam)));
      }
    } else {
      add(m, panel(front_outline(0, h * 0.72f, w / 2 - 0.006f, h * 0.17f, 0.002f), x0, x1, screen()));
      const float kw = (w - 0.014f) / 3, kh = h * 0.45f / 5;
      for (int row = 0; row < 5; ++row) {
        for (int col = 0; col < 3; ++col) {
          const float z = -w / 2 + 0.007f + kw * (static_cast<float>(col) + 0.5f);
          const float y = h * 0.5f - kh * (static_cast<float>(row) + 0.5f);
          add(m, box(Vec3(-t / 2 - 0.001f, y, z), Vec3(0.0015f, kh * 0.35f, kw * 0.38f), keys));
        }
      }
      if (dims.chance(0.3))
        add(m, cylinder(Vec3(0, h - 0.005f, w / 2 - 0.008f), Vec3(0, h + 0.03f, w / 2 - 0.008f), 0.004f, 10, body));
    }
    return m;
  }
  // A desk phone: a wedge with a sloping keypad and the handset across its back.
  const float d = uni(dims, 0.16f, 0.22f), w = uni(dims, 0.17f, 0.23f);
  const float hf = uni(dims, 0.03f, 0.05f), hb = uni(dims, 0.07f, 0.1f);
  const std::vector<Vec2> side = {{-d / 2, 0}, {d / 2, 0}, {d / 2, hb}, {-d / 2, hf}};
  add(m, extrusion(side, -w / 2, w / 2, body));
  const float slope = std::atan2(hb - hf, d);
  const Eigen::Matrix3f tilt = rotation(Vec3::UnitZ(), slope * 180.0f / kPi);
  auto surface = [&](float x) { return hf + (hb - hf) * (x + d / 2) / d; };
  for (int row = 0; row < 4; ++row) {
    for (int col = 0; col < 3; ++col) {
      const float x = -d / 2 + 0.02f + 0.018f * static_cast<float>(row);
      const float z = w * 0.15f + 0.02f * (static_cast<float>(col) - 1);
      add(m, box(Vec3(x, surface(x) + 0.003f, z), Vec3(0.006f, 0.004f, 0.007f), tilt, keys));
    }
  }
  add(m, box(Vec3(-d / 2 + 0.04f, surface(-d / 2 + 0.04f) + 0.002f, -w * 0.22f), Vec3(0.022f, 0.002f, 0.035f), tilt,
             screen()));
  // The handset rests along p2 on the high back edge.
  const float hx = d / 2 - 0.035f, hy = hb + 0.022f, span = w / 2 - 0.01f;
  add(m, beam(Vec3(hx, hy, -span + 0.03f), Vec3(hx, hy, span - 0.03f), 0.012f, 0.016f, body));
  for (const float z : {-span + 0.03f, span - 0.03f}) {
    add(m, ellipsoid(Vec3(hx, hy - 0.002f, z), Vec3(0.028f, 0.02f, 0.032f), body, 14, 8));
  }
  return m;
}

Mesh lamp(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color base_color = mat.chance(0.5) ? metal(mat) : mat.chance(0.5) ? plastic(mat) : wood(mat);
  const Color shade_color = mat.chance(0.6) ? pale(mat) : mat.chance(0.5) ? fabric(mat) : base_color;

  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.35, 0.25, 0.25, 0.15}));  // table, floor, arm, globe
  Rng dims = s("dimensions");
  Rng base_rng = s("base");

  if (kind == 2) {  // an architect's lamp: base, two arms, a cone head looking forward and down
    const float br = uni(base_rng, 0.07f, 0.11f);
    add(m, base_rng.chance(0.6) ? cylinder(Vec3(0.05f, 0, 0), Vec3(0.05f, 0.03f, 0), br, 28, base_color)
                                : box(Vec3(0.05f, 0.015f, 0), Vec3(br, 0.015f, br * 0.8f), base_color));
    const float l1 = uni(dims, 0.3f, 0.45f), l2 = uni(dims, 0.3f, 0.45f);
    const float a1 = uni(dims, 55.0f, 80.0f) * kPi / 180, a2 = uni(dims, -20.0f, 20.0f) * kPi / 180;
    const Vec3 p0(0.05f, 0.03f, 0), p1 = p0 + l1 * Vec3(std::cos(a1) * 0.5f, std::sin(a1), 0);
    const Vec3 p2 = p1 + l2 * Vec3(-std::cos(a2), std::sin(a2), 0);
    const float r = uni(dims, 0.006f, 0.012f);
    add(m, cylinder(p0, p1, r, 10, base_color));
    add(m, cylinder(p1, p2, r, 10, base_color));
    add(m, sphere(p1, r * 2, base_color, 10, 6));
    const float head = uni(dims, 0.06f, 0.1f), hl = uni(dims, 0.08f, 0.16f);
    const Vec3 dir = Vec3(-0.5f, -1.0f, 0).normalized();
    add(m, sphere(p2, r * 2, base_color, 10, 6));
    add(m, frustum(p2 - 0.02f * dir, p2 + hl * dir, head * 0.35f, head, 24, shade_color));
    return m;
  }

  float top = 0;    // where the shade sits
  if (kind == 1) {  // floor lamp
    const float br = uni(base_rng, 0.12f, 0.2f);
    const Vec2 foot[] = {{br, 0}, {br, 0.02f}, {br * 0.5f, 0.04f}, {0.02f, 0.05f}};
    add(m, lathe(foot, Vec3::Zero(), 32, base_color));
    top = uni(dims, 1.3f, 1.75f);
    if (dims.chance(0.35)) {  // an arc lamp: the stem bends over and the shade hangs
      const float reach = uni(dims, 0.5f, 0.9f);
      const std::vector<Vec3> path = {Vec3(0, 0.04f, 0), Vec3(0, top, 0), Vec3(-reach, top + 0.15f, 0),
                                      Vec3(-reach * 1.1f, top - 0.05f, 0)};
      add(m, tube(fillet(path, 0.35f, 10), 0.012f, 10, base_color));
      const Vec3 c(-reach * 1.1f, top - 0.05f, 0);
      const float r = uni(dims, 0.15f, 0.25f);
      add(m, frustum(c + Vec3(0, 0.02f, 0), c - Vec3(0, 0.18f, 0), 0.3f * r, r, 28, shade_color));
      return m;
    }
    add(m, cylinder(Vec3(0, 0.04f, 0), Vec3(0, top, 0), uni(dims, 0.008f, 0.016f), 12, base_color));
  } else {
    const int style = static_cast<int>(base_rng.below(3));
    const float bh = uni(base_rng, 0.12f, 0.35f), br = uni(base_rng, 0.05f, 0.1f);
    if (style == 0) {  // a vase
      const Vec2 vase[] = {{0, 0},          {br * 0.7f, 0}, {br, bh * 0.35f}, {br * 0.85f, bh * 0.75f},
                           {br * 0.3f, bh}, {0, bh}};
      add(m, lathe(vase, Vec3::Zero(), 28, base_color));
    } else if (style == 1) {
      add(m, cylinder(Vec3(0, 0, 0), Vec3(0, bh, 0), br, 28, base_color));
    } else {
      add(m, box(Vec3(0, bh / 2, 0), Vec3(br, bh / 2, br), base_color));
    }
    const float stem = kind == 3 ? 0.03f : uni(dims, 0.1f, 0.3f);
    top = bh + stem;
    add(m, cylinder(Vec3(0, bh - 0.01f, 0), Vec3(0, top + 0.05f, 0), 0.008f, 10, metal(base_rng)));
  }
  Rng shade = s("shade");
  if (kind == 3) {
    const float r = uni(shade, 0.1f, 0.2f);
    add(m, sphere(Vec3(0, top + r * 0.95f, 0), r, shade_color, 24, 14));
    return m;
  }
  const float scale = kind == 1 ? 1.3f : 1.0f;
  // A table lamp's shade stays narrower than the lamp is tall, or it reads as a drum.
  const float rb = std::min(uni(shade, 0.12f, 0.22f) * scale, kind == 1 ? 1.0f : 0.45f * top),
              rt = rb * uni(shade, 0.5f, 1.0f);
  const float sh = uni(shade, 0.14f, 0.28f) * scale;
  if (kind == 1 && shade.chance(0.4)) {  // a torchiere: a bowl open upwards
    add(m, frustum(Vec3(0, top - 0.02f, 0), Vec3(0, top + sh * 0.6f, 0), rb * 0.3f, rb * 1.2f, 28, shade_color));
  } else {
    const float lift = sh * 0.4f;
    add(m, frustum(Vec3(0, top - lift, 0), Vec3(0, top - lift + sh, 0), rb, rt, 32, shade_color));
    add(m, sphere(Vec3(0, top - lift + sh + 0.015f, 0), 0.015f, base_color, 8, 5));
  }
  return m;
}

}  // namespace ptn::data::synth
