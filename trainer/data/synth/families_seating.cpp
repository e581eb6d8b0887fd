// Chairs, benches and sofas: the seat faces -p0, the back is towards +p0.
#include <algorithm>
#include <cmath>

#include "trainer/data/synth/family.h"

namespace ptn::data::synth {
namespace {

// Tilts a back part about the seat's rear edge (top towards +p0).
Mesh tilted(const Mesh& part, const Vec3& pivot, float degrees) {
  Eigen::Affine3f t = Eigen::Translation3f(pivot) * Eigen::AngleAxisf(-degrees * 3.14159265f / 180.0f, Vec3::UnitZ()) *
                      Eigen::Translation3f(-pivot);
  return transformed(part, t);
}

// A leg from a point under the seat to the floor, in one of three profiles.
Mesh leg(const Vec3& top, const Vec3& foot, float half, int profile, const Color& color) {
  switch (profile) {
    case 0: return beam(top, foot, half, color);
    case 1: return cylinder(top, foot, half, 12, color);
    default: return frustum(top, foot, half, 0.6f * half, 12, color);
  }
}

}  // namespace

Mesh chair(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const bool wooden = mat.chance(0.55);
  const Color frame = wooden ? wood(mat) : metal(mat);
  const Color soft = mat.chance(0.5) ? fabric(mat) : leather(mat);
  const int seat_material = static_cast<int>(weighted(mat, {0.45, 0.35, 0.2}));  // frame, soft, plastic
  const Color seat_color = seat_material == 0 ? frame : seat_material == 1 ? soft : plastic(mat);

  Rng dims = s("dimensions");
  const float width = uni(dims, 0.40f, 0.56f);   // along p2
  const float depth = uni(dims, 0.38f, 0.52f);   // along p0
  const float height = uni(dims, 0.41f, 0.48f);  // top of the seat board
  const float thick = uni(dims, 0.025f, 0.07f);
  const float xb = depth / 2, xf = -depth / 2;

  Rng base_rng = s("base");
  const int base = static_cast<int>(weighted(base_rng, {0.55, 0.2, 0.15, 0.1}));  // legs, pedestal, sled, sides

  // Seat board.
  Rng seat_rng = s("seat");
  const int shape = static_cast<int>(weighted(seat_rng, {0.4, 0.3, base == 1 ? 0.4 : 0.12, 0.15}));
  std::vector<Vec2> outline;
  if (shape == 0) outline = rounded_rect(depth / 2, width / 2, 0.005f, 1);
  if (shape == 1) outline = rounded_rect(depth / 2, width / 2, uni(seat_rng, 0.04f, 0.12f), 4);
  if (shape == 2) outline = ellipse(depth / 2, width / 2, 28);
  if (shape == 3) {
    const float back_half = width / 2 * uni(seat_rng, 0.75f, 0.9f);
    outline = {Vec2(xf, -width / 2), Vec2(xb, -back_half), Vec2(xb, back_half), Vec2(xf, width / 2)};
  }
  add(m, plate(outline, height - thick, height, seat_color));
  float seat_top = height;
  Rng cushion_rng = s("cushion");
  if (seat_material != 1 && cushion_rng.chance(0.3)) {
    const float ch = uni(cushion_rng, 0.03f, 0.06f);
    add(m, rounded_box(Vec3(0.01f, height + ch / 2, 0), Vec3(depth / 2 - 0.03f, ch / 2, width / 2 - 0.03f), 0.03f, 3,
                       soft));
    seat_top += ch;
  }

  // Base.
  const float under = height - thick;
  const float inset = uni(base_rng, 0.015f, 0.04f);
  const float leg_half = uni(base_rng, 0.012f, 0.025f);
  bool arms_allowed = true;
  if (base == 0) {
    const int profile = static_cast<int>(base_rng.below(3));
    const float splay = base_rng.chance(0.35) ? uni(base_rng, 0.01f, 0.05f) : 0.0f;
    const float lx = depth / 2 - inset - leg_half, lz = width / 2 - inset - leg_half;
    for (const float sx : {-1.0f, 1.0f}) {
      add_pair(m, leg(Vec3(sx * lx, under, lz), Vec3(sx * (lx + splay), 0, lz + splay), leg_half, profile, frame));
    }
    if (base_rng.chance(0.4)) {  // stretchers between the legs
      const float y = uni(base_rng, 0.1f, 0.2f), f = y / under;
      const float sx = lx + splay * (1 - f), sz = lz + splay * (1 - f), r = 0.5f * leg_half;
      add_pair(m, cylinder(Vec3(-sx, y, sz), Vec3(sx, y, sz), r, 8, frame));
      add(m, cylinder(Vec3(-sx, y + 0.03f, -sz), Vec3(-sx, y + 0.03f, sz), r, 8, frame));
      add(m, cylinder(Vec3(sx, y + 0.03f, -sz), Vec3(sx, y + 0.03f, sz), r, 8, frame));
    }
    if (base_rng.chance(0.5)) {  // an apron under the seat board
      const float ah = uni(base_rng, 0.04f, 0.08f);
      add(m, box(Vec3(0, under - ah / 2, 0), Vec3(lx, ah / 2, lz), frame));
    }
  } else if (base == 1) {
    const Color metal_color = metal(base_rng);
    const float column_r = uni(base_rng, 0.02f, 0.035f);
    add(m, cylinder(Vec3(0, 0.06f, 0), Vec3(0, under, 0), column_r, 16, metal_color));
    add(m, cylinder(Vec3(0, under - 0.06f, 0), Vec3(0, under, 0), 0.07f, 16, metal_color));  // the mechanism
    if (base_rng.chance(0.65)) {                                                             // a star base on casters
      const int spokes = base_rng.chance(0.8) ? 5 : 4;
      const float reach = uni(base_rng, 0.24f, 0.32f);
      for (int k = 0; k < spokes; ++k) {
        const float a = 2 * 3.14159265f * (static_cast<float>(k) + 0.5f) / static_cast<float>(spokes);
        const Vec3 end(reach * std::cos(a), 0.05f, reach * std::sin(a));
        add(m, beam(Vec3(0, 0.09f, 0), end, 0.02f, 0.015f, metal_color));
        add(m, sphere(end - Vec3(0, 0.022f, 0), 0.025f, dark_grey(base_rng), 10, 6));
      }
    } else {  // a tulip foot
      const float r = uni(base_rng, 0.2f, 0.28f);
      const Vec2 profile[] = {{r, 0}, {r, 0.015f}, {0.5f * r, 0.04f}, {column_r * 1.5f, 0.1f}};
      add(m, lathe(profile, Vec3::Zero(), 28, metal_color));
    }
  } else if (base == 2) {
    const float z = width / 2 - inset, r = uni(base_rng, 0.01f, 0.016f);
    const float front = xf + inset, back = xb - inset;
    const std::vector<Vec3> path = {Vec3(front + 0.02f, under, z), Vec3(front - 0.01f, r, z), Vec3(back + 0.03f, r, z),
                                    Vec3(back, under, z)};
    add_pair(m, tube(fillet(path, 0.06f, 5), r, 10, frame));
    add(m, cylinder(Vec3(back + 0.02f, 0.12f, -z), Vec3(back + 0.02f, 0.12f, z), r, 10, frame));
  } else {
    const float t = uni(base_rng, 0.02f, 0.05f), top = height + uni(base_rng, 0.14f, 0.24f);
    add_pair(m, box(Vec3(0, top / 2, width / 2 + t / 2), Vec3(depth / 2, top / 2, t / 2), frame));
    arms_allowed = false;
  }

  // Back.
  Rng back_rng = s("back");
  const float back_h = uni(back_rng, base == 1 ? 0.38f : 0.32f, 0.6f);
  const float tilt = uni(back_rng, 0.0f, 14.0f);
  const int style = static_cast<int>(weighted(back_rng, {0.3, 0.2, 0.2, base == 1 ? 0.6 : 0.2}));
  const float post = std::max(leg_half, 0.012f);
  const float px = xb - post, pz = width / 2 - inset - post;
  const Vec3 pivot(px, under, 0);
  const float top = seat_top + back_h;
  Mesh back;
  if (style == 3) {  // upholstered
    const float bt = uni(back_rng, 0.05f, 0.1f);
    back.append(rounded_box(Vec3(px, (seat_top + top) / 2 + 0.01f, 0),
                            Vec3(bt / 2, (top - seat_top) / 2, width / 2 - uni(back_rng, 0.0f, 0.04f)), 0.04f, 3,
                            seat_material == 1 ? seat_color : soft));
    if (base != 1) add_pair(back, beam(Vec3(px, under, pz), Vec3(px, seat_top + 0.1f, pz), post, frame));
  } else {
    const bool posts = style != 0 || back_rng.chance(0.6);
    if (posts) add_pair(back, beam(Vec3(px, under, pz), Vec3(px, top, pz), post, frame));
    const float inner = posts ? pz - post : width / 2;
    if (style == 0) {  // a solid panel in the upper part
      const float from = seat_top + (posts ? uni(back_rng, 0.05f, 0.5f) * back_h : 0.0f);
      back.append(
          box(Vec3(px, (from + top) / 2, 0), Vec3(uni(back_rng, 0.008f, 0.02f), (top - from) / 2, inner), seat_color));
    } else if (style == 1) {  // horizontal slats
      const int slats = 2 + static_cast<int>(back_rng.below(4));
      const float sh = uni(back_rng, 0.025f, 0.06f);
      const float lowest = seat_top + uni(back_rng, 0.1f, 0.5f) * back_h;
      for (int k = 0; k < slats; ++k) {
        const float y = top - sh / 2 - (top - sh / 2 - lowest) * static_cast<float>(k) / static_cast<float>(slats);
        back.append(box(Vec3(px, y, 0), Vec3(0.01f, sh / 2, inner), frame));
      }
    } else {  // spindles under a top rail
      const float rail = uni(back_rng, 0.03f, 0.07f);
      back.append(box(Vec3(px, top - rail / 2, 0), Vec3(post * 0.9f, rail / 2, inner), frame));
      const int n = 3 + static_cast<int>(back_rng.below(5));
      const float r = uni(back_rng, 0.006f, 0.012f);
      for (int k = 0; k < n; ++k) {
        const float z = -inner + 2 * inner * (static_cast<float>(k) + 1) / static_cast<float>(n + 1);
        back.append(cylinder(Vec3(px, seat_top, z), Vec3(px, top - rail / 2, z), r, 8, frame));
      }
    }
  }
  add(m, tilted(back, pivot, tilt));

  // Arms.
  Rng arm_rng = s("arms");
  if (arms_allowed && arm_rng.chance(base == 1 ? 0.55 : 0.3)) {
    const float ay = seat_top + uni(arm_rng, 0.17f, 0.25f);
    const float az = width / 2 + uni(arm_rng, -0.02f, 0.03f);
    const float ahalf = uni(arm_rng, 0.015f, 0.035f);
    const Color arm_color = arm_rng.chance(0.5) ? frame : seat_color;
    if (base == 1) {
      add_pair(m, beam(Vec3(0.02f, under, az), Vec3(0.02f, ay, az), 0.012f, 0.025f, metal(arm_rng)));
      add_pair(m, rounded_box(Vec3(0.0f, ay + 0.012f, az), Vec3(0.13f, 0.012f, ahalf + 0.01f), 0.02f, 3,
                              dark_grey(arm_rng)));
    } else {
      const float front = xf + 0.03f;
      add_pair(m, beam(Vec3(front - 0.02f, ay, az), Vec3(px, ay, az), ahalf, 0.012f, arm_color));
      add_pair(m, beam(Vec3(front, under, az), Vec3(front, ay, az), 0.012f, frame));
      add_pair(m, beam(Vec3(px, under, az), Vec3(px, ay, az), 0.012f, frame));
    }
  }
  return m;
}

Mesh bench(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color wood_color = wood(mat);
  const Color frame = mat.chance(0.5) ? wood_color : metal(mat);

  Rng dims = s("dimensions");
  const float length = uni(dims, 1.0f, 1.9f);  // along p2
  const float depth = uni(dims, 0.3f, 0.46f);
  const float height = uni(dims, 0.4f, 0.48f);
  const float thick = uni(dims, 0.03f, 0.07f);
  const float under = height - thick;

  Rng seat_rng = s("seat");
  if (seat_rng.chance(0.5)) {
    add(m, box(Vec3(0, height - thick / 2, 0), Vec3(depth / 2, thick / 2, length / 2), wood_color));
  } else {
    const int slats = 3 + static_cast<int>(seat_rng.below(3));
    const float gap = uni(seat_rng, 0.008f, 0.02f);
    const float w = (depth - gap * static_cast<float>(slats - 1)) / static_cast<float>(slats);
    for (int k = 0; k < slats; ++k) {
      const float x = -depth / 2 + w / 2 + static_cast<float>(k) * (w + gap);
      add(m, box(Vec3(x, height - thick / 4, 0), Vec3(w / 2, thick / 4, length / 2), wood_color));
    }
    add(m, box(Vec3(0, height - thick * 0.75f, 0), Vec3(depth / 2 - 0.01f, thick / 4, length / 2 - 0.05f), frame));
  }

  Rng legs = s("legs");
  const int base = static_cast<int>(weighted(legs, {0.35, 0.3, 0.2, 0.15}));
  const float end = length / 2 - uni(legs, 0.03f, 0.15f);
  const float half = uni(legs, 0.018f, 0.035f);
  if (base == 0) {
    for (const float x : {-depth / 2 + half + 0.01f, depth / 2 - half - 0.01f}) {
      add_pair(m, beam(Vec3(x, under, end), Vec3(x, 0, end), half, frame));
    }
    if (length > 1.4f && legs.chance(0.6)) {
      add(m, box(Vec3(0, 0.12f, 0), Vec3(0.012f, 0.02f, end), frame));
    }
  } else if (base == 1) {  // slab ends
    const float t = uni(legs, 0.025f, 0.06f);
    add_pair(m, box(Vec3(0, under / 2, end), Vec3(depth / 2 - 0.01f, under / 2, t / 2), frame));
  } else if (base == 2) {  // tubular frames
    const float r = uni(legs, 0.012f, 0.02f);
    const std::vector<Vec3> path = {Vec3(-depth / 2 + 0.02f, under, end), Vec3(-depth / 2 + 0.03f, 0.0f, end),
                                    Vec3(depth / 2 - 0.03f, 0.0f, end), Vec3(depth / 2 - 0.02f, under, end)};
    add_pair(m, tube(fillet(path, 0.05f, 4), r, 10, frame));
  } else {  // cast ends: an A-frame outline, extruded thin
    const float t = uni(legs, 0.02f, 0.04f), w = depth / 2;
    const std::vector<Vec2> outline = {{-w - 0.03f, 0.0f}, {-w + 0.04f, 0.0f}, {0.0f, under * 0.55f}, {w - 0.04f, 0.0f},
                                       {w + 0.03f, 0.0f},  {w * 0.8f, under},  {-w * 0.8f, under}};
    const Mesh e = extrusion(outline, end - t / 2, end + t / 2, frame);
    add(m, e);
    add(m, mirrored_p2(e));
  }

  Rng back_rng = s("back");
  if (back_rng.chance(0.45)) {
    const float back_h = uni(back_rng, 0.3f, 0.45f), tilt = uni(back_rng, 4.0f, 16.0f);
    const float px = depth / 2 - 0.02f;
    Mesh back;
    add_pair(back, beam(Vec3(px, under, end), Vec3(px, height + back_h, end), 0.02f, frame));
    const int slats = 1 + static_cast<int>(back_rng.below(4));
    const float sh = back_h * uni(back_rng, 0.45f, 0.8f) / static_cast<float>(slats);
    for (int k = 0; k < slats; ++k) {
      const float y = height + back_h - sh / 2 - static_cast<float>(k) * sh * 1.35f;
      back.append(box(Vec3(px, y, 0), Vec3(0.012f, sh / 2, length / 2 - 0.02f), wood_color));
    }
    add(m, tilted(back, Vec3(px, height, 0), tilt));
    if (back_rng.chance(0.5)) {
      const float ay = height + uni(back_rng, 0.18f, 0.25f);
      add_pair(m, beam(Vec3(-depth / 2 + 0.02f, ay, end + 0.02f), Vec3(px, ay, end + 0.02f), 0.025f, 0.012f, frame));
      add_pair(m, beam(Vec3(-depth / 2 + 0.05f, under, end + 0.02f), Vec3(-depth / 2 + 0.05f, ay, end + 0.02f), 0.015f,
                       frame));
    }
  }
  return m;
}

Mesh sofa(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color cover = mat.chance(0.7) ? fabric(mat) : leather(mat);
  const Color cushion_color = mat.chance(0.75) ? cover : tint(cover, uni(mat, 0.75f, 1.25f));
  const Color foot = mat.chance(0.5) ? wood(mat) : metal(mat);

  Rng dims = s("dimensions");
  const float width = uni(dims, 1.4f, 2.5f);
  const float depth = uni(dims, 0.8f, 1.0f);
  const float leg_h = dims.chance(0.7) ? uni(dims, 0.04f, 0.16f) : 0.0f;
  const float base_top = leg_h + uni(dims, 0.2f, 0.3f);
  const float seat_t = uni(dims, 0.1f, 0.16f);
  const float seat_top = std::max(base_top + seat_t, 0.38f);
  const float height = uni(dims, 0.72f, 0.95f);
  const float back_t = uni(dims, 0.14f, 0.25f);

  Rng arm_rng = s("arms");
  const int arms = static_cast<int>(weighted(arm_rng, {0.45, 0.3, 0.15, 0.1}));  // box, rolled, thin, none
  const float arm_w = arms == 2 ? uni(arm_rng, 0.05f, 0.09f) : arms == 3 ? 0.0f : uni(arm_rng, 0.12f, 0.25f);
  const float arm_h = std::min(uni(arm_rng, 0.55f, 0.7f), height - 0.05f);
  const float inner = width / 2 - arm_w;

  // The base and the back frame.
  add(m, box(Vec3(0, (leg_h + base_top) / 2, 0), Vec3(depth / 2, (base_top - leg_h) / 2, inner), cover));
  add(m,
      box(Vec3(depth / 2 - back_t / 2, (leg_h + height) / 2, 0), Vec3(back_t / 2, (height - leg_h) / 2, inner), cover));
  if (arms != 3) {
    const float z = inner + arm_w / 2;
    if (arms == 1) {  // rolled arms: a profile rounded on top, extruded across the arm's width
      const auto profile = rounded_rect(depth / 2, (arm_h - leg_h) / 2, arm_w * 0.5f, 5);
      std::vector<Vec2> moved;
      for (const auto& q : profile) moved.emplace_back(q.x(), q.y() + (arm_h + leg_h) / 2);
      const Mesh arm = extrusion(moved, inner, width / 2, cover);
      add(m, arm);
      add(m, mirrored_p2(arm));
    } else {
      add_pair(m, box(Vec3(0, (leg_h + arm_h) / 2, z), Vec3(depth / 2, (arm_h - leg_h) / 2, arm_w / 2), cover));
    }
  }

  // Cushions.
  Rng cushion_rng = s("cushions");
  const int seats = width < 1.7f ? 2 : cushion_rng.chance(0.6) ? 3 : 2;
  const float cw = 2 * inner / static_cast<float>(seats);
  const float seat_depth = depth - back_t;
  const float round = uni(cushion_rng, 0.01f, 0.05f);
  for (int k = 0; k < seats; ++k) {
    const float z = -inner + cw * (static_cast<float>(k) + 0.5f);
    add(m, rounded_box(Vec3(-back_t / 2, seat_top - seat_t / 2, z), Vec3(seat_depth / 2, seat_t / 2, cw / 2 - 0.005f),
                       round, 3, cushion_color));
  }
  if (cushion_rng.chance(0.6)) {  // loose back cushions leaning on the frame
    const float bt = uni(cushion_rng, 0.1f, 0.18f), top = height - uni(cushion_rng, 0.0f, 0.06f);
    const float x = depth / 2 - back_t - bt / 2;
    for (int k = 0; k < seats; ++k) {
      const float z = -inner + cw * (static_cast<float>(k) + 0.5f);
      Mesh c = rounded_box(Vec3(x, (seat_top + top) / 2, z), Vec3(bt / 2, (top - seat_top) / 2, cw / 2 - 0.01f), 0.04f,
                           3, cushion_color);
      add(m, tilted(c, Vec3(x + bt / 2, seat_top, 0), 8.0f));
    }
  }
  Rng chaise = s("chaise");
  if (chaise.chance(0.2)) {  // a chaise longue on the right-hand end (+p2)
    const float extra = uni(chaise, 0.5f, 0.8f), cz = inner - cw / 2;
    add(m, box(Vec3(-depth / 2 - extra / 2, (leg_h + base_top) / 2, cz),
               Vec3(extra / 2, (base_top - leg_h) / 2, cw / 2), cover));
    add(m, rounded_box(Vec3(-depth / 2 - extra / 2 + 0.01f, seat_top - seat_t / 2, cz),
                       Vec3(extra / 2, seat_t / 2, cw / 2 - 0.005f), round, 3, cushion_color));
  }

  if (leg_h > 0) {
    Rng leg_rng = s("legs");
    const float r = uni(leg_rng, 0.015f, 0.03f);
    const bool round_legs = leg_rng.chance(0.5);
    for (const float x : {-depth / 2 + 0.05f, depth / 2 - 0.05f}) {
      const Vec3 top(x, leg_h, width / 2 - 0.05f), bottom(x, 0, width / 2 - 0.05f);
      add_pair(m, round_legs ? frustum(top, bottom, r, 0.7f * r, 10, foot) : beam(top, bottom, r, foot));
    }
  }
  return m;
}

}  // namespace ptn::data::synth
