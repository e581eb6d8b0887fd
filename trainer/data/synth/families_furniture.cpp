// Tables, beds and storage furniture (cabinet, wardrobe, bookshelf); fronts face -p0.
#include <algorithm>
#include <cmath>

#include "trainer/data/synth/family.h"

namespace ptn::data::synth {

Mesh table(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color top_color = mat.chance(0.12) ? srgb(0.72f, 0.8f, 0.82f) : mat.chance(0.15) ? pale(mat) : wood(mat);
  const Color frame = mat.chance(0.55) ? wood(mat) : metal(mat);

  Rng dims = s("dimensions");
  const int kind = static_cast<int>(weighted(dims, {0.5, 0.25, 0.25}));  // dining, coffee, side or bar
  float length = 0, depth = 0, height = 0;
  if (kind == 0) {
    length = uni(dims, 1.0f, 2.0f), depth = uni(dims, 0.7f, 1.0f), height = uni(dims, 0.7f, 0.78f);
  } else if (kind == 1) {
    length = uni(dims, 0.8f, 1.3f), depth = uni(dims, 0.45f, 0.75f), height = uni(dims, 0.35f, 0.48f);
  } else {
    length = uni(dims, 0.4f, 0.75f), depth = length * uni(dims, 0.8f, 1.0f);
    height = dims.chance(0.3) ? uni(dims, 0.95f, 1.1f) : uni(dims, 0.5f, 0.75f);
  }
  const float thick = uni(dims, 0.02f, 0.06f);

  Rng top_rng = s("top");
  const int shape = static_cast<int>(weighted(top_rng, {0.4, 0.2, kind == 2 ? 0.5 : 0.2, 0.15}));
  std::vector<Vec2> outline;
  if (shape == 0) outline = rounded_rect(depth / 2, length / 2, 0.004f, 1);
  if (shape == 1) outline = rounded_rect(depth / 2, length / 2, uni(top_rng, 0.05f, 0.2f), 4);
  if (shape == 2) {
    length = depth = std::min(std::max(length, depth), 1.3f);
    outline = ellipse(depth / 2, depth / 2, 40);
  }
  if (shape == 3) outline = ellipse(depth / 2, length / 2, 40);
  add(m, plate(outline, height - thick, height, top_color));
  const bool round = shape >= 2;
  const float under = height - thick;

  Rng base_rng = s("base");
  const int base = static_cast<int>(weighted(base_rng, {0.45, round ? 0.45 : 0.12, 0.15, 0.1, round ? 0.2 : 0.0}));
  const float half = uni(base_rng, 0.015f, 0.04f) * (kind == 1 ? 1.2f : 1.0f);
  // Legs sit inside the top's outline: a rectangle, or one inscribed in the ellipse.
  const float shrink = round ? 0.68f : 1.0f;
  const float lx = depth / 2 * shrink - half - uni(base_rng, 0.02f, 0.06f);
  const float lz = length / 2 * shrink - half - uni(base_rng, 0.02f, 0.06f);
  if (base == 0) {
    const int profile = static_cast<int>(base_rng.below(3));
    for (const float x : {-lx, lx}) {
      const Vec3 a(x, under, lz), b(x, 0, lz);
      add_pair(m, profile == 0   ? beam(a, b, half, frame)
                  : profile == 1 ? cylinder(a, b, half, 12, frame)
                                 : frustum(a, b, half, 0.55f * half, 12, frame));
    }
    if (base_rng.chance(0.55)) {
      const float ah = uni(base_rng, 0.04f, 0.1f);
      add(m, box(Vec3(0, under - ah / 2, 0), Vec3(lx, ah / 2, lz), frame));
    }
  } else if (base == 1) {  // a pedestal
    const float r = uni(base_rng, 0.03f, 0.08f), foot = std::min(lx, lz) * uni(base_rng, 0.7f, 1.0f) + half;
    add(m, cylinder(Vec3(0, 0.02f, 0), Vec3(0, under, 0), r, 20, frame));
    if (base_rng.chance(0.5)) {
      const Vec2 profile[] = {{foot, 0}, {foot, 0.02f}, {r * 1.3f, 0.08f}, {r, 0.1f}};
      add(m, lathe(profile, Vec3::Zero(), 32, frame));
    } else {
      for (int k = 0; k < 4; ++k) {
        const float a = 3.14159265f / 2 * static_cast<float>(k) + 3.14159265f / 4;
        add(m, beam(Vec3(0, 0.05f, 0), Vec3(foot * std::cos(a), 0.0f, foot * std::sin(a)), 0.03f, 0.025f, frame));
      }
    }
  } else if (base == 2) {  // trestles at the ends with a stretcher
    const float w = uni(base_rng, 0.025f, 0.05f);
    for (const float z : {-lz, lz}) {
      add(m, box(Vec3(0, under / 2, z), Vec3(w, under / 2, w), frame));
      add(m, box(Vec3(0, 0.025f, z), Vec3(lx, 0.025f, w * 1.2f), frame));
      add(m, box(Vec3(0, under - 0.025f, z), Vec3(lx * 0.9f, 0.025f, w), frame));
    }
    add(m, box(Vec3(0, under * uni(base_rng, 0.25f, 0.5f), 0), Vec3(0.02f, 0.03f, lz), frame));
  } else if (base == 3) {  // slab ends
    const float t = uni(base_rng, 0.02f, 0.05f);
    add_pair(m, box(Vec3(0, under / 2, length / 2 - t / 2 - 0.01f), Vec3(depth / 2 - 0.02f, under / 2, t / 2), frame));
  } else {  // three legs splayed from the centre
    for (int k = 0; k < 3; ++k) {
      const float a = 2 * 3.14159265f * static_cast<float>(k) / 3.0f;
      const float r = std::min(depth, length) * 0.38f;
      add(m, cylinder(Vec3(0.4f * r * std::cos(a), under, 0.4f * r * std::sin(a)),
                      Vec3(r * std::cos(a), 0, r * std::sin(a)), half, 10, frame));
    }
  }
  Rng shelf = s("shelf");
  if (kind == 1 && !round && base != 1 && shelf.chance(0.4)) {
    add(m, box(Vec3(0, uni(shelf, 0.08f, 0.15f), 0), Vec3(lx, 0.012f, lz), top_color));
  }
  return m;
}

Mesh bed(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color frame = mat.chance(0.6) ? wood(mat) : mat.chance(0.5) ? fabric(mat) : metal(mat);
  const Color sheet = pale(mat);
  const Color cover = mat.chance(0.7) ? fabric(mat) : pale(mat);

  Rng dims = s("dimensions");
  const float length = uni(dims, 1.95f, 2.15f);  // along p0, head at +p0
  const float width = dims.chance(0.35) ? uni(dims, 0.9f, 1.2f) : uni(dims, 1.4f, 1.9f);
  const float leg_h = dims.chance(0.6) ? uni(dims, 0.06f, 0.2f) : 0.0f;
  const float frame_top = leg_h + uni(dims, 0.15f, 0.3f);
  const float mattress = uni(dims, 0.15f, 0.28f);
  const float top = frame_top + mattress - 0.05f;

  const float rail = uni(dims, 0.03f, 0.06f);
  add(m, box(Vec3(0, (leg_h + frame_top) / 2, 0), Vec3(length / 2, (frame_top - leg_h) / 2, width / 2), frame));
  add(m, rounded_box(Vec3(0, frame_top - 0.05f + mattress / 2, 0),
                     Vec3(length / 2 - rail, mattress / 2, width / 2 - rail), 0.05f, 3, sheet));
  if (leg_h > 0) {
    for (const float x : {-length / 2 + 0.05f, length / 2 - 0.05f}) {
      add_pair(m, beam(Vec3(x, leg_h, width / 2 - 0.05f), Vec3(x, 0, width / 2 - 0.05f), 0.03f, frame));
    }
  }

  // Headboard at +p0, an optional lower footboard at -p0.
  Rng head = s("headboard");
  const float hb_top = top + uni(head, 0.3f, 0.8f);
  const float hb_t = uni(head, 0.04f, 0.1f);
  const int style = static_cast<int>(weighted(head, {0.4, 0.3, 0.2, 0.1}));  // panel, padded, spindles, posts
  const float hx = length / 2 + hb_t / 2;
  if (style == 0) {
    add(m, box(Vec3(hx, hb_top / 2, 0), Vec3(hb_t / 2, hb_top / 2, width / 2 + 0.02f), frame));
  } else if (style == 1) {
    add(m, box(Vec3(hx, (leg_h + frame_top) / 2, 0), Vec3(hb_t / 2, (frame_top - leg_h) / 2, width / 2), frame));
    add(m, rounded_box(Vec3(hx, (frame_top + hb_top) / 2, 0),
                       Vec3(hb_t / 2 + 0.02f, (hb_top - frame_top) / 2, width / 2 + 0.03f), 0.04f, 3,
                       head.chance(0.5) ? cover : frame));
  } else {
    add_pair(m, beam(Vec3(hx, 0, width / 2), Vec3(hx, hb_top, width / 2), 0.035f, frame));
    add(m, box(Vec3(hx, hb_top - 0.04f, 0), Vec3(0.025f, 0.04f, width / 2), frame));
    if (style == 2) {
      const int n = 5 + static_cast<int>(head.below(8));
      for (int k = 0; k < n; ++k) {
        const float z = -width / 2 + width * (static_cast<float>(k) + 1) / static_cast<float>(n + 1);
        add(m, cylinder(Vec3(hx, frame_top, z), Vec3(hx, hb_top - 0.04f, z), 0.012f, 8, frame));
      }
    } else {
      add(m, box(Vec3(hx, (frame_top + top) / 2 + 0.1f, 0), Vec3(0.02f, 0.1f, width / 2), frame));
    }
  }
  Rng foot = s("footboard");
  if (foot.chance(0.5)) {
    const float ft = top + uni(foot, -0.05f, 0.25f);
    add(m, box(Vec3(-length / 2 - hb_t / 2, ft / 2, 0), Vec3(hb_t / 2, ft / 2, width / 2 + 0.02f), frame));
  }

  // Pillows at the head, a blanket over the rest.
  Rng bedding = s("bedding");
  const int pillows = width > 1.3f ? 2 : 1;
  const float pw = (width - 2 * rail - 0.1f) / static_cast<float>(pillows);
  for (int k = 0; k < pillows; ++k) {
    const float z = -width / 2 + rail + 0.05f + pw * (static_cast<float>(k) + 0.5f);
    add(m, ellipsoid(Vec3(length / 2 - rail - 0.22f, top + 0.04f, z), Vec3(0.2f, 0.07f, pw / 2 - 0.03f), sheet, 16, 8));
  }
  if (bedding.chance(0.8)) {
    const float bl = (length - 2 * rail) * uni(bedding, 0.55f, 0.75f);
    const float drop = uni(bedding, 0.05f, mattress);
    add(m, box(Vec3(-length / 2 + rail + bl / 2 - 0.01f, top + 0.01f - drop / 2, 0),
               Vec3(bl / 2, drop / 2 + 0.01f, width / 2 - rail + 0.015f), cover));
  }
  return m;
}

namespace {

// A handle on a front at -p0 (face at x): a knob or a bar along `along` (unit p1 or p2).
void handle(Mesh& m, Rng& rng, int kind, float x, float y, float z, const Vec3& along, const Color& color) {
  if (kind == 0) {
    add(m, sphere(Vec3(x - 0.015f, y, z), 0.014f, color, 10, 6));
    add(m, cylinder(Vec3(x + 0.002f, y, z), Vec3(x - 0.01f, y, z), 0.006f, 8, color));
  } else {
    const float half = uni(rng, 0.04f, 0.1f) * (along.y() > 0.5f ? 1.8f : 1.0f);
    const Vec3 c(x - 0.012f, y, z);
    add(m, beam(c - half * along, c + half * along, 0.006f, color));
    add(m, box(Vec3(x - 0.006f, y, z) - 0.8f * half * along, Vec3(0.007f, 0.005f, 0.005f), color));
    add(m, box(Vec3(x - 0.006f, y, z) + 0.8f * half * along, Vec3(0.007f, 0.005f, 0.005f), color));
  }
}

// Feet of a carcass: a recessed plinth, legs, or nothing. Returns the carcass's bottom.
float carcass_base(Mesh& m, Rng& rng, int kind, float depth, float width, const Color& color, const Color& leg_color) {
  if (kind == 0) {
    const float h = uni(rng, 0.05f, 0.11f);
    add(m, box(Vec3(0.01f, h / 2, 0), Vec3(depth / 2 - 0.03f, h / 2, width / 2 - 0.02f), tint(color, 0.8f)));
    return h;
  }
  if (kind == 1) {
    const float h = uni(rng, 0.1f, 0.22f), r = uni(rng, 0.015f, 0.03f), splay = rng.chance(0.5) ? 0.03f : 0.0f;
    for (const float x : {-depth / 2 + 0.04f, depth / 2 - 0.04f}) {
      const float sx = x < 0 ? -splay : splay;
      add_pair(m, frustum(Vec3(x, h, width / 2 - 0.04f), Vec3(x + sx, 0, width / 2 - 0.04f + splay), r, 0.6f * r, 10,
                          leg_color));
    }
    return h;
  }
  return 0.0f;
}

}  // namespace

Mesh cabinet(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color body = mat.chance(0.6) ? wood(mat) : mat.chance(0.5) ? pale(mat) : paint(mat);
  const Color fronts = mat.chance(0.7) ? tint(body, uni(mat, 0.82f, 0.92f)) : mat.chance(0.5) ? wood(mat) : pale(mat);
  const Color knobs = metal(mat);

  Rng dims = s("dimensions");
  const float width = uni(dims, 0.6f, 1.7f);
  const float depth = uni(dims, 0.4f, 0.55f);
  const float body_h = std::min(uni(dims, 0.5f, 1.0f), width * 1.3f);

  Rng base_rng = s("base");
  const float bottom = carcass_base(m, base_rng, static_cast<int>(weighted(base_rng, {0.4, 0.35, 0.25})), depth, width,
                                    body, base_rng.chance(0.5) ? body : metal(base_rng));
  const float top = bottom + body_h;
  add(m, box(Vec3(0, (bottom + top) / 2, 0), Vec3(depth / 2, body_h / 2, width / 2), body));
  Rng top_rng = s("top");
  const float over = top_rng.chance(0.6) ? uni(top_rng, 0.005f, 0.025f) : 0.0f;
  const float tt = uni(top_rng, 0.02f, 0.04f);
  add(m, box(Vec3(-over / 2, top + tt / 2, 0), Vec3(depth / 2 + over / 2, tt / 2, width / 2 + over), fronts));

  // The front: rows of drawers, sometimes above a row of doors.
  Rng front = s("front");
  const int columns = width < 0.8f ? 1 : 1 + static_cast<int>(front.below(width > 1.2f ? 3 : 2));
  const bool doors = width > 0.9f && front.chance(0.35);
  const int rows = 2 + static_cast<int>(front.below(doors ? 1 : 4));
  const float gap = uni(front, 0.006f, 0.014f), proud = uni(front, 0.006f, 0.015f);
  const int handle_kind = static_cast<int>(front.below(2));
  const float x = -depth / 2 - proud;
  const float cw = (width - gap) / static_cast<float>(columns);
  const float door_h = doors ? body_h * uni(front, 0.5f, 0.65f) : 0.0f;
  const float rh = (body_h - door_h - gap) / static_cast<float>(rows);
  for (int c = 0; c < columns; ++c) {
    const float zc = -width / 2 + gap / 2 + cw * (static_cast<float>(c) + 0.5f);
    for (int r = 0; r < rows; ++r) {
      const float yc = top - gap / 2 - rh * (static_cast<float>(r) + 0.5f);
      add(m, box(Vec3(x + proud / 2, yc, zc), Vec3(proud / 2, rh / 2 - gap / 2, cw / 2 - gap / 2), fronts));
      handle(m, front, handle_kind, x, yc, zc, Vec3::UnitZ(), knobs);
    }
    if (doors) {
      const float yc = bottom + gap / 2 + door_h / 2;
      for (const float side : {-1.0f, 1.0f}) {
        const float z = zc + side * cw / 4;
        add(m, box(Vec3(x + proud / 2, yc, z), Vec3(proud / 2, door_h / 2 - gap / 2, cw / 4 - gap / 2), fronts));
        handle(m, front, 0, x, yc + door_h * 0.3f, zc + side * 0.04f, Vec3::UnitY(), knobs);
      }
    }
  }
  return m;
}

Mesh wardrobe(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color body = mat.chance(0.65) ? wood(mat) : mat.chance(0.5) ? pale(mat) : paint(mat);
  // Doors a shade off the carcass, so that their seams read at 64 pixels.
  const Color fronts = mat.chance(0.75) ? tint(body, uni(mat, 0.82f, 0.92f)) : wood(mat);
  const Color handles = metal(mat);

  Rng dims = s("dimensions");
  const float width = uni(dims, 0.8f, 1.8f);
  const float depth = uni(dims, 0.5f, 0.65f);
  const float body_h = uni(dims, 1.65f, 2.1f);

  Rng base_rng = s("base");
  const float bottom = carcass_base(m, base_rng, base_rng.chance(0.5) ? 1 : 0, depth, width, body, wood(base_rng));
  const float top = bottom + body_h;
  add(m, box(Vec3(0, (bottom + top) / 2, 0), Vec3(depth / 2, body_h / 2, width / 2), body));
  Rng crown = s("crown");
  if (crown.chance(0.55)) {
    const float ch = uni(crown, 0.04f, 0.1f), over = uni(crown, 0.015f, 0.04f);
    add(m, box(Vec3(-over / 2, top + ch / 2, 0), Vec3(depth / 2 + over / 2, ch / 2, width / 2 + over), body));
  }

  Rng front = s("front");
  const int doors = width < 1.15f ? 2 : 2 + static_cast<int>(front.below(2));
  const int drawers = front.chance(0.35) ? 1 + static_cast<int>(front.below(2)) : 0;
  const float gap = 0.015f, proud = 0.015f, x = -depth / 2 - proud;
  const float drawer_h = uni(front, 0.14f, 0.22f);
  const float door_bottom = bottom + static_cast<float>(drawers) * drawer_h;
  const float dw = width / static_cast<float>(doors);
  const int handle_kind = front.chance(0.7) ? 1 : 0;
  const int mirror_door = front.chance(0.3) ? static_cast<int>(front.below(static_cast<std::uint32_t>(doors))) : -1;
  for (int d = 0; d < doors; ++d) {
    const float zc = -width / 2 + dw * (static_cast<float>(d) + 0.5f);
    const float yc = (door_bottom + top) / 2;
    add(m, box(Vec3(x + proud / 2, yc, zc), Vec3(proud / 2, (top - door_bottom) / 2 - gap, dw / 2 - gap / 2), fronts));
    if (d == mirror_door) {
      add(m, box(Vec3(x - 0.002f, yc, zc), Vec3(0.003f, (top - door_bottom) / 2 - 0.12f, dw / 2 - 0.08f),
                 srgb(0.78f, 0.84f, 0.88f)));
    }
    // The handle sits by the edge the door opens at: towards the middle, or the seam it shares.
    const bool left_edge = doors == 3 ? d != 0 : d == 1;
    const float hz = zc + (left_edge ? -1.0f : 1.0f) * (dw / 2 - 0.05f);
    handle(m, front, handle_kind, x, bottom + 1.0f, hz, Vec3::UnitY(), handles);
  }
  for (int k = 0; k < drawers; ++k) {
    const float yc = bottom + drawer_h * (static_cast<float>(k) + 0.5f);
    add(m, box(Vec3(x + proud / 2, yc, 0), Vec3(proud / 2, drawer_h / 2 - gap, width / 2 - gap), fronts));
    handle(m, front, 1, x, yc, 0, Vec3::UnitZ(), handles);
  }
  return m;
}

Mesh bookshelf(const Streams& s) {
  Mesh m;
  Rng mat = s("material");
  const Color board = mat.chance(0.6) ? wood(mat) : mat.chance(0.5) ? pale(mat) : dark_grey(mat);

  Rng dims = s("dimensions");
  const float width = uni(dims, 0.6f, 1.6f);
  const float depth = uni(dims, 0.25f, 0.4f);
  const float height = uni(dims, 0.8f, 2.1f);
  const float t = uni(dims, 0.018f, 0.035f);
  const float plinth = dims.chance(0.5) ? uni(dims, 0.04f, 0.1f) : 0.0f;

  add_pair(m, box(Vec3(0, height / 2, width / 2 - t / 2), Vec3(depth / 2, height / 2, t / 2), board));
  add(m, box(Vec3(0, height - t / 2, 0), Vec3(depth / 2, t / 2, width / 2 - t), board));
  if (plinth > 0)
    add(m, box(Vec3(-depth / 2 + 0.02f + t / 2, plinth / 2, 0), Vec3(t / 2, plinth / 2, width / 2 - t), board));
  Rng back = s("back");
  if (back.chance(0.8))
    add(m, box(Vec3(depth / 2 - 0.005f, height / 2, 0), Vec3(0.005f, height / 2, width / 2 - t), board));

  Rng shelf = s("shelves");
  const float inside = height - plinth - t;
  const int levels = std::max(2, static_cast<int>(std::lround(inside / uni(shelf, 0.28f, 0.4f))));
  const float pitch = inside / static_cast<float>(levels);
  const bool divider = width > 1.0f && shelf.chance(0.6);
  if (divider) add(m, box(Vec3(0, height / 2, 0), Vec3(depth / 2 - 0.01f, height / 2 - t, t / 2), board));

  Rng books = s("books");
  for (int level = 0; level < levels; ++level) {
    const float floor = plinth + pitch * static_cast<float>(level);
    add(m, box(Vec3(0, floor + t / 2, 0), Vec3(depth / 2, t / 2, width / 2 - t), board));
    const float room = pitch - t;
    // Books stand from the left side, with a few gaps and sometimes a lying stack.
    for (const float side : divider ? std::vector<float>{-1.0f, 1.0f} : std::vector<float>{0.0f}) {
      const float z0 = divider ? (side < 0 ? -width / 2 + t : t / 2) : -width / 2 + t;
      const float z1 = divider ? (side < 0 ? -t / 2 : width / 2 - t) : width / 2 - t;
      const float fill = uni(books, 0.3f, 0.95f);
      float z = z0 + uni(books, 0.0f, 0.1f);
      while (z < z0 + fill * (z1 - z0) - 0.05f) {
        const float w = uni(books, 0.015f, 0.05f);
        const float h = std::min(room * uni(books, 0.55f, 0.9f), 0.38f);
        const float d = depth * uni(books, 0.6f, 0.9f);
        add(m, box(Vec3(-depth / 2 + 0.01f + d / 2, floor + t + h / 2, z + w / 2), Vec3(d / 2, h / 2, w / 2 - 0.001f),
                   bright(books)));
        z += w + (books.chance(0.08) ? uni(books, 0.02f, 0.1f) : 0.0f);
      }
    }
  }
  return m;
}

}  // namespace ptn::data::synth
