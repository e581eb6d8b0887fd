// Airplanes, vessels and rifles: long along p0, the nose, bow or muzzle towards -p0.
#include <algorithm>
#include <cmath>

#include "trainer/data/synth/family.h"

namespace ptn::data::synth {
namespace {

// One wing half as a plate from the root (z = 0) to the tip (z = span), raised at
// the tip by `dihedral` degrees; le_* are leading-edge p0 positions.
Mesh wing_half(float le_root, float chord_root, float le_tip, float chord_tip, float span, float y, float thick,
               float dihedral, const Color& color) {
  const std::vector<Vec2> outline = {
      {le_root, 0.0f}, {le_tip, span}, {le_tip + chord_tip, span}, {le_root + chord_root, 0.0f}};
  Mesh w = plate(outline, -thick / 2, thick / 2, color);
  Eigen::Affine3f t =
      Eigen::Translation3f(0, y, 0) * Eigen::AngleAxisf(-dihedral * 3.14159265f / 180.0f, Vec3::UnitX());
  return transformed(w, t);
}

// A vertical fin in the (p0, p1) plane, `thick` across.
Mesh fin(float le_root, float chord_root, float le_tip, float chord_tip, float y0, float h, float z, float thick,
         const Color& color) {
  const std::vector<Vec2> outline = {
      {le_root, y0}, {le_root + chord_root, y0}, {le_tip + chord_tip, y0 + h}, {le_tip, y0 + h}};
  return extrusion(outline, z - thick / 2, z + thick / 2, color);
}

}  // namespace

Mesh airplane(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.4, 0.3, 0.3}));  // airliner, propeller plane, fighter
  Rng mat = s("material");
  const Color skin = kind == 2         ? srgb(0.55f, 0.58f, 0.6f) * uni(mat, 0.8f, 1.1f)
                     : mat.chance(0.7) ? pale(mat)
                                       : paint(mat);
  const Color accent = mat.chance(0.5) ? paint(mat) : skin;
  const Color engine = mat.chance(0.5) ? metal(mat) : skin;

  Rng dims = s("dimensions");
  const float length = kind == 0   ? uni(dims, 30.0f, 60.0f)
                       : kind == 1 ? uni(dims, 8.0f, 14.0f)
                                   : uni(dims, 15.0f, 20.0f);
  const float radius = length * (kind == 0   ? uni(dims, 0.045f, 0.06f)
                                 : kind == 1 ? uni(dims, 0.06f, 0.08f)
                                             : uni(dims, 0.04f, 0.055f));
  const float yc = radius * 2;

  // Fuselage: a nose, a straight barrel and a tail cone swept upwards.
  const float nose = kind == 2 ? 0.3f : uni(dims, 0.08f, 0.14f);
  const float tail = uni(dims, 0.22f, 0.3f);
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k <= 24; ++k) {
    const float t = static_cast<float>(k) / 24.0f;
    float r = 1.0f, lift = 0.0f;
    if (t < nose) r = kind == 2 ? 0.1f + 0.9f * t / nose : std::sqrt(std::max(0.02f, t / nose) * (2 - t / nose));
    if (t > 1 - tail) {
      const float u = (t - (1 - tail)) / tail;
      r = 1 - 0.8f * u;
      lift = 0.65f * u * u;
    }
    r = std::max(r, 0.06f);
    rings.push_back(
        ring_at(-length / 2 + length * t, Vec2(0, yc + radius * lift), ellipse(radius * r, radius * r, 18)));
  }
  add(m, loft(rings, skin));

  // Wings.
  Rng wing = s("wings");
  float span = 0, root = 0, tip = 0, sweep = 0, dihedral = 0, wy = yc;
  if (kind == 0) {
    span = length * uni(wing, 0.45f, 0.55f), root = length * uni(wing, 0.14f, 0.2f),
    tip = root * uni(wing, 0.25f, 0.4f);
    sweep = span * uni(wing, 0.45f, 0.75f), dihedral = uni(wing, 3.0f, 7.0f), wy = yc - radius * 0.55f;
  } else if (kind == 1) {
    span = length * uni(wing, 0.55f, 0.75f), root = length * uni(wing, 0.14f, 0.18f),
    tip = root * uni(wing, 0.6f, 1.0f);
    sweep = span * uni(wing, 0.0f, 0.1f), dihedral = uni(wing, 0.0f, 5.0f);
    wy = wing.chance(0.5) ? yc + radius * 0.85f : yc - radius * 0.6f;
  } else {
    span = length * uni(wing, 0.28f, 0.36f), root = length * uni(wing, 0.3f, 0.45f), tip = root * uni(wing, 0.1f, 0.3f);
    sweep = root - tip * uni(wing, 0.3f, 1.0f), dihedral = uni(wing, -3.0f, 2.0f), wy = yc;
  }
  const float le = -length / 2 + length * (kind == 2 ? uni(wing, 0.42f, 0.5f) : uni(wing, 0.32f, 0.42f));
  const float thick = std::max(0.06f * root * 0.3f, radius * 0.15f);
  add_pair(m, wing_half(le, root, le + sweep, tip, span / 2, wy, thick, dihedral, skin));

  // Tail: stabilisers and fins.
  const float tail_x = length / 2 - length * 0.12f, ty = yc + radius * 0.6f;
  const float hs = span * (kind == 2 ? 0.45f : 0.3f), hr = length * 0.1f;
  const bool t_tail = kind == 1 && wing.chance(0.25);
  const float fin_h = radius * (kind == 2 ? 2.2f : 2.8f);
  if (kind == 2 && wing.chance(0.5)) {  // twin canted fins
    for (const float z : {-radius * 0.6f, radius * 0.6f}) {
      Mesh f = fin(tail_x - hr * 0.2f, hr * 1.2f, tail_x + hr * 0.4f, hr * 0.5f, ty, fin_h, 0, thick, accent);
      Eigen::Affine3f t = Eigen::Translation3f(0, ty, z) *
                          Eigen::AngleAxisf((z > 0 ? -1.0f : 1.0f) * 0.3f, Vec3::UnitX()) *
                          Eigen::Translation3f(0, -ty, 0);
      add(m, transformed(f, t));
    }
  } else {
    add(m, fin(tail_x - hr * 0.3f, hr * 1.4f, tail_x + hr * 0.5f, hr * 0.7f, ty, fin_h, 0, thick, accent));
  }
  const float hy = t_tail ? ty + fin_h : ty;
  add_pair(m, wing_half(tail_x, hr, tail_x + hr * 0.5f, hr * 0.5f, hs / 2, hy, thick * 0.8f, 0, skin));

  // Engines or propellers.
  Rng eng = s("engines");
  if (kind == 0) {
    const int pairs = eng.chance(0.7) ? 1 : 2;
    const float er = radius * uni(eng, 0.4f, 0.55f), el = er * uni(eng, 3.0f, 4.0f);
    for (int k = 0; k < pairs; ++k) {
      const float f = pairs == 1 ? 0.33f : 0.25f + 0.3f * static_cast<float>(k);
      const float z = span / 2 * f, x = le + sweep * f - el * 0.55f;
      const float under_wing = wy + z * std::tan(dihedral * 3.14159265f / 180.0f);  // the wing rises outwards
      const float y = under_wing - er - thick;
      add_pair(m, frustum(Vec3(x, y, z), Vec3(x + el, y, z), er, er * 0.75f, 20, engine));
      add_pair(m,
               box(Vec3(x + el * 0.7f, under_wing - er * 0.5f, z), Vec3(el * 0.3f, er * 0.5f, thick * 0.5f), engine));
    }
  } else if (kind == 1) {
    const Vec3 tip_point(-length / 2, yc, 0);
    add(m, frustum(tip_point + Vec3(0.05f, 0, 0), tip_point - Vec3(radius * 0.5f, 0, 0), radius * 0.35f, 0.0f, 16,
                   accent));
    const int blades = 2 + static_cast<int>(eng.below(3));
    const float blade = radius * uni(eng, 2.2f, 3.0f);
    for (int k = 0; k < blades; ++k) {
      const float a = 2 * 3.14159265f * static_cast<float>(k) / static_cast<float>(blades) + 0.4f;
      const Vec3 dir(0, std::cos(a), std::sin(a));
      add(m, beam(tip_point - Vec3(radius * 0.1f, 0, 0), tip_point - Vec3(radius * 0.1f, 0, 0) + blade * dir,
                  radius * 0.12f, radius * 0.03f, dark_grey(eng)));
    }
  } else {
    add(m, ellipsoid(Vec3(-length / 2 + length * 0.22f, yc + radius * 0.8f, 0),
                     Vec3(length * 0.1f, radius * 0.55f, radius * 0.5f), glass(), 18, 8));
    add_pair(m, box(Vec3(le - length * 0.02f, yc - radius * 0.1f, radius * 0.95f),
                    Vec3(length * 0.12f, radius * 0.5f, radius * 0.3f), skin));
    add(m, cylinder(Vec3(length / 2 - 0.02f * length, yc + radius * 0.35f, 0),
                    Vec3(length / 2 + 0.03f * length, yc + radius * 0.35f, 0), radius * 0.35f, 16, dark_grey(eng)));
  }
  if (kind == 0) {  // a row of windows along both sides
    add_pair(m, box(Vec3(0, yc + radius * 0.3f, radius * 0.98f), Vec3(length * 0.33f, radius * 0.07f, radius * 0.04f),
                    glass()));
    add(m, ellipsoid(Vec3(-length / 2 + length * nose * 0.7f, yc + radius * 0.45f, 0),
                     Vec3(length * 0.02f, radius * 0.25f, radius * 0.6f), glass(), 14, 6));
  }
  return m;
}

Mesh vessel(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind =
      static_cast<int>(weighted(kind_rng, {0.3, 0.25, 0.2, 0.15, 0.1}));  // sail, yacht, cargo, tug, warship
  Rng mat = s("material");
  const Color hull = kind == 4 ? srgb(0.5f, 0.53f, 0.56f) : mat.chance(0.5) ? pale(mat) : paint(mat);
  const Color deck = kind == 4 ? tint(hull, 0.8f) : mat.chance(0.5) ? wood(mat) : pale(mat);
  const Color super = kind == 4 ? hull : pale(mat);

  Rng dims = s("dimensions");
  const float lengths[5][2] = {{8.0f, 14.0f}, {12.0f, 30.0f}, {90.0f, 180.0f}, {15.0f, 30.0f}, {80.0f, 150.0f}};
  const float beams[5] = {0.3f, 0.27f, 0.15f, 0.32f, 0.12f};
  const float depths[5] = {0.12f, 0.12f, 0.09f, 0.14f, 0.08f};
  const float length = uni(dims, lengths[kind][0], lengths[kind][1]);
  const float beam_w = length * beams[kind] * uni(dims, 0.85f, 1.15f);
  const float depth = length * depths[kind] * uni(dims, 0.85f, 1.15f);
  const float sheer = depth * uni(dims, 0.1f, 0.35f);

  // The hull: a loft from a fine bow to a broad transom, the keel rising at the bow.
  std::vector<std::vector<Vec3>> rings;
  for (int k = 0; k <= 20; ++k) {
    const float t = static_cast<float>(k) / 20.0f;
    const float b =
        beam_w / 2 *
        std::max(0.03f, std::min(1.0f, std::sqrt(t / 0.45f)) * (1 - 0.15f * std::max(0.0f, t - 0.6f) / 0.4f));
    const float top = depth + sheer * (1 - t) * (1 - t);
    const float keel = depth * 0.45f * std::max(0.0f, 1 - t / 0.25f) + depth * 0.1f * std::max(0.0f, t - 0.85f) / 0.15f;
    const std::vector<Vec2> section = {
        {0, keel}, {b * 0.6f, keel + 0.12f * depth}, {b * 0.95f, 0.5f * depth},        {b, top},
        {-b, top}, {-b * 0.95f, 0.5f * depth},       {-b * 0.6f, keel + 0.12f * depth}};
    rings.push_back(ring_at(-length / 2 + length * t, Vec2::Zero(), section));
  }
  add(m, loft(rings, hull));
  auto deck_at = [&](float t) { return depth + sheer * (1 - t) * (1 - t); };
  auto x_at = [&](float t) { return -length / 2 + length * t; };
  add(m, box(Vec3(x_at(0.6f), deck_at(0.6f), 0), Vec3(length * 0.38f, depth * 0.02f, beam_w / 2 * 0.88f), deck));

  Rng top = s("superstructure");
  if (kind == 0) {  // mast, boom and two sails over a small cabin
    const float mx = x_at(uni(top, 0.3f, 0.4f)), mh = length * uni(top, 1.1f, 1.4f), dy = deck_at(0.35f);
    add(m,
        box(Vec3(mx + length * 0.12f, dy + depth * 0.3f, 0), Vec3(length * 0.15f, depth * 0.3f, beam_w * 0.3f), super));
    add(m, cylinder(Vec3(mx, dy, 0), Vec3(mx, dy + mh, 0), length * 0.008f, 10, metal(top)));
    const float boom_y = dy + depth * 0.9f, boom_end = x_at(0.92f);
    add(m, cylinder(Vec3(mx, boom_y, 0), Vec3(boom_end, boom_y, 0), length * 0.006f, 8, metal(top)));
    const Color sail = pale(top);
    const std::vector<Vec2> main = {
        {mx + 0.05f, boom_y + 0.05f}, {boom_end, boom_y + 0.05f}, {mx + 0.05f, dy + mh * 0.95f}};
    add(m, extrusion(main, -0.02f, 0.02f, sail));
    if (top.chance(0.8)) {
      const std::vector<Vec2> jib = {
          {mx - 0.05f, dy + mh * 0.8f}, {mx - 0.05f, dy + 0.3f}, {x_at(0.03f), deck_at(0.03f) + 0.1f}};
      add(m, extrusion(jib, -0.02f, 0.02f, sail));
    }
  } else if (kind == 1) {  // a motor yacht: decks stepping back, dark window bands
    const int tiers = 1 + static_cast<int>(top.below(3));
    float x0 = x_at(uni(top, 0.22f, 0.3f)), x1 = x_at(uni(top, 0.8f, 0.9f)), y = deck_at(0.5f), w = beam_w / 2 * 0.85f;
    for (int k = 0; k < tiers; ++k) {
      const float h = depth * uni(top, 0.5f, 0.7f);
      const std::vector<Vec2> side = {{x0 + h * 0.9f, y}, {x1, y}, {x1, y + h}, {x0 + h * 1.6f, y + h}};
      add(m, extrusion(side, -w, w, super));
      add_pair(m, box(Vec3((x0 + x1) / 2 + h, y + h * 0.6f, w),
                      Vec3((x1 - x0) / 2 - h * 1.2f, h * 0.18f, 0.02f * length), glass()));
      x0 += (x1 - x0) * 0.25f, x1 -= (x1 - x0) * 0.1f, y += h, w *= 0.85f;
    }
  } else if (kind == 2) {  // a container ship: bridge aft, stacks of containers
    const float bx = x_at(uni(top, 0.8f, 0.86f)), dy = deck_at(0.83f), bh = depth * uni(top, 1.4f, 2.0f);
    add(m, box(Vec3(bx, dy + bh / 2, 0), Vec3(length * 0.04f, bh / 2, beam_w / 2 * 0.9f), super));
    add(m, box(Vec3(bx - length * 0.035f, dy + bh * 0.85f, 0), Vec3(length * 0.008f, bh * 0.06f, beam_w / 2 * 0.92f),
               glass()));
    add(m,
        box(Vec3(bx + length * 0.07f, dy + bh * 0.4f, 0), Vec3(length * 0.02f, bh * 0.4f, beam_w * 0.12f), paint(top)));
    const float cl = length * 0.05f, ch = depth * 0.32f, cw = beam_w * 0.12f;
    const int bays = static_cast<int>(length * 0.6f / (cl * 1.05f)), rows = 6;
    for (int b = 0; b < bays; ++b) {
      const float x = x_at(0.15f) + (static_cast<float>(b) + 0.5f) * cl * 1.05f;
      const float t = (x + length / 2) / length;
      const int stack = 1 + static_cast<int>(top.below(4));
      for (int r = 0; r < rows; ++r) {
        const float z = (static_cast<float>(r) - (rows - 1) / 2.0f) * cw * 1.05f;
        if (std::abs(z) + cw / 2 > beam_w / 2 * std::min(1.0f, std::sqrt(t / 0.45f)) * 0.9f) continue;
        for (int h = 0; h < stack; ++h) {
          add(m, box(Vec3(x, deck_at(t) + ch * (static_cast<float>(h) + 0.5f), z),
                     Vec3(cl / 2, ch / 2 * 0.97f, cw / 2 * 0.95f), bright(top)));
        }
      }
    }
  } else if (kind == 3) {  // a tug: tall wheelhouse forward, a mast, a low working deck aft
    const float wx = x_at(uni(top, 0.3f, 0.4f)), dy = deck_at(0.35f), wh = depth * uni(top, 0.9f, 1.3f);
    add(m, box(Vec3(wx, dy + wh / 2, 0), Vec3(length * 0.12f, wh / 2, beam_w / 2 * 0.75f), super));
    add(m, box(Vec3(wx, dy + wh + depth * 0.3f, 0), Vec3(length * 0.08f, depth * 0.3f, beam_w / 2 * 0.7f), super));
    add(m, box(Vec3(wx - length * 0.08f, dy + wh + depth * 0.35f, 0),
               Vec3(0.02f * length, depth * 0.12f, beam_w / 2 * 0.68f), glass()));
    add(m, cylinder(Vec3(wx + length * 0.03f, dy + wh, 0), Vec3(wx + length * 0.03f, dy + wh + depth * 1.5f, 0),
                    length * 0.01f, 8, metal(top)));
    add(m, cylinder(Vec3(wx + length * 0.14f, dy, 0), Vec3(wx + length * 0.14f, dy + wh * 1.2f, 0), beam_w * 0.1f, 16,
                    paint(top)));
  } else {  // a warship: turrets fore and aft, a central superstructure with a mast
    const float dy = deck_at(0.5f), sh = depth * uni(top, 1.0f, 1.5f);
    const std::vector<Vec2> side = {
        {x_at(0.38f), dy}, {x_at(0.66f), dy}, {x_at(0.64f), dy + sh}, {x_at(0.43f), dy + sh}};
    add(m, extrusion(side, -beam_w * 0.35f, beam_w * 0.35f, super));
    add(m, cylinder(Vec3(x_at(0.5f), dy + sh, 0), Vec3(x_at(0.5f), dy + sh * 2.2f, 0), length * 0.006f, 8, super));
    add(m, box(Vec3(x_at(0.5f), dy + sh * 1.8f, 0), Vec3(length * 0.005f, length * 0.003f, beam_w * 0.25f), super));
    for (const float t : {0.2f, 0.8f}) {
      const float x = x_at(t), y = deck_at(t);
      add(m, cylinder(Vec3(x, y, 0), Vec3(x, y + depth * 0.35f, 0), beam_w * 0.16f, 16, super));
      const float dir = t < 0.5f ? -1.0f : 1.0f;
      add(m, cylinder(Vec3(x, y + depth * 0.2f, 0), Vec3(x + dir * length * 0.06f, y + depth * 0.25f, 0),
                      length * 0.004f, 8, tint(super, 0.7f)));
    }
  }
  return m;
}

Mesh rifle(const Streams& s) {
  Mesh m;
  Rng kind_rng = s("kind");
  const int kind = static_cast<int>(weighted(kind_rng, {0.4, 0.4, 0.2}));  // hunting, assault, sniper
  Rng mat = s("material");
  const Color steel = mat.chance(0.7) ? dark_grey(mat) : metal(mat);
  const Color stock_color = kind == 0 ? wood(mat) : mat.chance(0.75) ? dark_grey(mat) : srgb(0.55f, 0.48f, 0.35f);

  Rng dims = s("dimensions");
  const float length = kind == 0 ? uni(dims, 1.0f, 1.2f) : kind == 1 ? uni(dims, 0.85f, 1.0f) : uni(dims, 1.15f, 1.35f);
  const float w = uni(dims, 0.018f, 0.025f);  // half thickness of stock and receiver
  const float butt = length / 2, stock_len = length * uni(dims, 0.28f, 0.34f);
  const float rx1 = butt - stock_len, rx0 = rx1 - length * uni(dims, 0.18f, 0.24f);  // receiver from rx0 to rx1
  const float drop = uni(dims, 0.1f, 0.15f);

  // Stock: a side profile extruded across; hunting stocks run on under the barrel.
  std::vector<Vec2> stock;
  if (kind == 0) {
    const float fx = rx0 - length * uni(dims, 0.15f, 0.22f);
    stock = {{butt, 0.01f},        {butt, -drop}, {rx1 + 0.05f, -0.06f}, {rx1, -0.05f},      {rx0, -0.04f},
             {fx + 0.02f, -0.03f}, {fx, -0.015f}, {rx1, -0.01f},         {rx1 + 0.06f, 0.0f}};
  } else {
    stock = {{butt, 0.02f}, {butt, -drop}, {butt - 0.03f, -drop}, {rx1 + 0.02f, -0.04f}, {rx1, -0.03f}, {rx1, 0.02f}};
  }
  add(m, extrusion(stock, -w, w, stock_color));
  add(m, box(Vec3((rx0 + rx1) / 2, -0.005f, 0), Vec3((rx1 - rx0) / 2, 0.03f, w * 0.9f), steel));

  // Barrel, muzzle, and the furniture under it.
  const float muzzle = -length / 2, br = uni(dims, 0.008f, 0.012f) * (kind == 2 ? 1.3f : 1.0f);
  add(m, cylinder(Vec3(rx0 + 0.01f, 0.005f, 0), Vec3(muzzle, 0.005f, 0), br, 12, steel));
  add(m, cylinder(Vec3(muzzle + 0.05f, 0.005f, 0), Vec3(muzzle, 0.005f, 0), br * 1.5f, 12, steel));
  Rng parts = s("parts");
  if (kind != 0) {
    const float hl = length * uni(parts, 0.22f, 0.3f);
    add(m, box(Vec3(rx0 - hl / 2, -0.002f, 0), Vec3(hl / 2, 0.022f, w * 1.1f), kind == 1 ? stock_color : steel));
    // Pistol grip and magazine.
    add(m, beam(Vec3(rx1 - 0.02f, -0.03f, 0), Vec3(rx1 + 0.02f, -0.13f, 0), w * 0.9f, 0.018f, stock_color));
    const float mx = rx0 + (rx1 - rx0) * 0.35f;
    if (kind == 1 && parts.chance(0.6)) {  // a curved magazine
      // Its centre line curves forwards (towards -p0) on the way down.
      std::vector<Vec2> outline;
      for (int k = 0; k <= 6; ++k) {
        const float u = static_cast<float>(k) / 6.0f;
        outline.emplace_back(mx + 0.02f - 0.07f * u * u, -0.03f - 0.2f * u);
      }
      for (int k = 6; k >= 0; --k) {
        const float u = static_cast<float>(k) / 6.0f;
        outline.emplace_back(mx - 0.025f - 0.07f * u * u, -0.03f - 0.2f * u);
      }
      add(m, extrusion(outline, -w * 0.7f, w * 0.7f, steel));
    } else {
      add(m, beam(Vec3(mx, -0.03f, 0), Vec3(mx + 0.01f, -0.03f - uni(parts, 0.06f, 0.15f), 0), w * 0.7f, 0.02f, steel));
    }
  }
  // The trigger guard.
  add(m, tube(fillet(std::vector<Vec3>{Vec3(rx1 - 0.075f, -0.035f, 0), Vec3(rx1 - 0.075f, -0.065f, 0),
                                       Vec3(rx1 - 0.01f, -0.065f, 0), Vec3(rx1 - 0.005f, -0.045f, 0)},
                     0.015f, 3),
              0.003f, 6, steel));
  // A scope on two rings, or iron sights.
  if (kind != 1 ? parts.chance(0.85) : parts.chance(0.3)) {
    const float sl = length * uni(parts, 0.25f, 0.32f), sr = uni(parts, 0.012f, 0.018f), sy = 0.06f;
    const float sx1 = rx1 + 0.02f, sx0 = sx1 - sl;
    add(m, cylinder(Vec3(sx0 + 0.05f, sy, 0), Vec3(sx1 - 0.04f, sy, 0), sr, 16, steel));
    add(m, frustum(Vec3(sx0 + 0.05f, sy, 0), Vec3(sx0, sy, 0), sr, sr * 1.6f, 16, steel));
    add(m, frustum(Vec3(sx1 - 0.04f, sy, 0), Vec3(sx1, sy, 0), sr, sr * 1.3f, 16, steel));
    for (const float x : {sx0 + sl * 0.3f, sx0 + sl * 0.7f})
      add(m, box(Vec3(x, (sy + 0.02f) / 2, 0), Vec3(0.008f, (sy - 0.02f) / 2, w * 0.6f), steel));
  } else {
    add(m, box(Vec3(muzzle + 0.03f, 0.005f + br + 0.012f, 0), Vec3(0.006f, 0.012f, 0.003f), steel));
    add(m, box(Vec3(rx1 - 0.03f, 0.04f, 0), Vec3(0.01f, 0.015f, w * 0.6f), steel));
  }
  if (kind == 2 && parts.chance(0.6)) {  // a bipod folded down
    const float bx = muzzle + length * 0.3f;
    for (const float z : {-0.03f, 0.03f})
      add(m, cylinder(Vec3(bx, -0.01f, 0), Vec3(bx - 0.06f, -0.2f, z * 3), 0.006f, 8, steel));
  }
  return m;
}

}  // namespace ptn::data::synth
