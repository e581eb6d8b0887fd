// The projection and volume losses against the double-precision reference (gradients
// and loss values), finite-difference checks of both gradients (reference and device),
// accumulation, determinism, and shape errors.
#include <cmath>
#include <cstring>
#include <tuple>

#include "nn/losses.h"
#include "tests/vk_test.h"

namespace ptn::test {
namespace {

struct ProjectionCase {
  nn::Shape pred;                    // [B, K, H, W]
  std::uint32_t stored;              // V
  std::vector<std::uint32_t> views;  // K indices < V
};

// Batch 1 and more, planes no multiple of the workgroup size, view subsets with
// repeats, and the paper's step (6 objects x 24 views of 32x32).
std::vector<ProjectionCase> projection_cases() {
  std::vector<std::uint32_t> all(24);
  for (std::uint32_t k = 0; k < 24; ++k) all[k] = k;
  return {{{1, 1, 1, 1}, 1, {0}},
          {{1, 3, 5, 7}, 24, {23, 0, 11}},
          {{2, 4, 9, 13}, 8, {7, 7, 2, 0}},
          {{3, 8, 8, 8}, 24, {0, 3, 6, 9, 12, 15, 18, 21}},
          {{6, 24, 32, 32}, 24, all}};
}

const std::vector<nn::Shape> kVolumeShapes = {{1, 1, 1, 1, 1}, {1, 1, 3, 5, 7}, {2, 1, 9, 10, 11}, {6, 1, 32, 32, 32}};

class LossesTest : public VkTest {
 protected:
  rt::Buffer upload_views(const std::vector<std::uint32_t>& views) {
    rt::Buffer b = ctx().buffer(views.size() * 4, rt::MemoryKind::Device, "views");
    ctx().upload(b, views);
    return b;
  }
  static float loss_of(rt::Context& ctx, const rt::Buffer& loss) { return ctx.download<float>(loss)[0]; }
};

// Masks are 0/1 like silhouettes; predictions are probabilities.
std::vector<float> mask_values(std::size_t n, std::uint32_t seed) {
  auto m = random_floats(n, seed, 0.0f, 1.0f);
  for (float& v : m) v = v < 0.4f ? 1.0f : 0.0f;
  return m;
}

// Gradient: one rounded difference times a rounded scale, within 4e-7 relative.
void expect_grad_near(const std::vector<float>& got, const std::vector<double>& want) {
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got[i], want[i], 4e-7 * std::abs(want[i]) + 1e-30) << i;
}

TEST_F(LossesTest, ProjectionLossMatchesTheReference) {
  for (const auto& c : projection_cases()) {
    SCOPED_TRACE("pred " + nn::to_string(c.pred) + ", V = " + std::to_string(c.stored));
    const nn::Shape ms{c.pred[0], c.stored, c.pred[2], c.pred[3]};
    const auto p = random_floats(nn::numel(c.pred), 1, 0.0f, 1.0f), m = mask_values(nn::numel(ms), 2);
    nn::Tensor pt = upload(c.pred, p, "pred"), mt = upload(ms, m, "masks"), gt(ctx(), c.pred, "grad");
    rt::Buffer views = upload_views(c.views), loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
    rt::Graph g(ctx());
    nn::projection_loss(g, pt, mt, views, gt, loss, {.weight = 1.5f});
    g.run();
    std::vector<double> grad(p.size());
    const double want = nn::projection_loss_reference(to_double(p), c.pred, m, ms, c.views, 1.5, grad);
    expect_grad_near(ctx().download<float>(gt.buffer()), grad);
    // Loss: fp32 terms summed by reduce_sum, within 1e-5 relative.
    EXPECT_NEAR(loss_of(ctx(), loss), want, 1e-5 * want);
  }
}

TEST_F(LossesTest, VolumeLossMatchesTheReference) {
  for (const nn::Shape& s : kVolumeShapes) {
    SCOPED_TRACE(nn::to_string(s));
    const auto p = random_floats(nn::numel(s), 3, 0.0f, 1.0f), v = mask_values(nn::numel(s), 4);
    nn::Tensor pt = upload(s, p, "pred"), vt = upload(s, v, "target"), gt(ctx(), s, "grad");
    rt::Buffer loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
    rt::Graph g(ctx());
    nn::volume_loss(g, pt, vt, gt, loss, {.weight = 0.5f});
    g.run();
    std::vector<double> grad(p.size());
    const double want = nn::volume_loss_reference(to_double(p), s[0], v, 0.5, grad);
    expect_grad_near(ctx().download<float>(gt.buffer()), grad);
    EXPECT_NEAR(loss_of(ctx(), loss), want, 1e-5 * want);  // as above
  }
}

// PTN-Comb: the volume's gradient gets the volume loss's on top of what is there, in the
// storage build (a plane of 210) and, on CPU devices, the CPU build (512).
TEST_F(LossesTest, AccumulateAddsToTheGradient) {
  for (const nn::Shape& s : {nn::Shape{2, 1, 5, 6, 7}, nn::Shape{2, 1, 8, 8, 8}}) {
    SCOPED_TRACE(nn::to_string(s));
    const auto p = random_floats(nn::numel(s), 5, 0.0f, 1.0f), v = mask_values(nn::numel(s), 6);
    const auto before = random_floats(nn::numel(s), 7, -0.01f, 0.01f);
    nn::Tensor pt = upload(s, p, "pred"), vt = upload(s, v, "target"), gt = upload(s, before, "grad");
    rt::Buffer loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
    rt::Graph g(ctx());
    nn::volume_loss(g, pt, vt, gt, loss, {.weight = 1.0f, .accumulate = true});
    g.run();
    std::vector<double> grad(p.size());
    const double want = nn::volume_loss_reference(to_double(p), s[0], v, 1.0, grad);
    EXPECT_NEAR(loss_of(ctx(), loss), want, 1e-5 * want);
    const auto got = ctx().download<float>(gt.buffer());
    // Three fp32 roundings (difference, scale, sum) of values below 0.51: within 1.2e-7 absolute.
    for (std::size_t i = 0; i < got.size(); ++i) ASSERT_NEAR(got[i], before[i] + grad[i], 1.2e-7) << i;
  }
}

// Central differences of the double reference, step 1e-3: the loss is quadratic, so
// the difference is exact up to rounding (below 1e-10).
TEST_F(LossesTest, ReferenceGradientsMatchFiniteDifferences) {
  const double h = 1e-3;
  const nn::Shape ps{2, 3, 4, 5}, ms{2, 6, 4, 5};
  const std::vector<std::uint32_t> views{5, 0, 2};
  auto p = to_double(random_floats(nn::numel(ps), 8, 0.0f, 1.0f));
  const auto m = mask_values(nn::numel(ms), 9);
  std::vector<double> grad(p.size()), scratch(p.size());
  nn::projection_loss_reference(p, ps, m, ms, views, 2.0, grad);
  const auto proj = [&] { return nn::projection_loss_reference(p, ps, m, ms, views, 2.0, scratch); };
  const auto vol = [&] { return nn::volume_loss_reference(p, 2, std::span(m).first(p.size()), 3.0, scratch); };
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_NEAR(grad[i], central_difference(proj, p, i, h), 1e-10) << i;
  nn::volume_loss_reference(p, 2, std::span(m).first(p.size()), 3.0, grad);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_NEAR(grad[i], central_difference(vol, p, i, h), 1e-10) << i;
}

// The device's gradients against central differences of the device's own fp32 loss,
// one recorded graph replayed per perturbed element. Step 0.25 (exact for a quadratic);
// the loss (about 1) is summed to within a few ulps, 1e-6, so the difference is good
// to about 1e-6 / 0.5: tolerance 1e-5 absolute.
TEST_F(LossesTest, DeviceGradientsMatchFiniteDifferencesOfTheDeviceLoss) {
  const float h = 0.25f;
  const nn::Shape ps{2, 3, 4, 5}, ms{2, 6, 4, 5};
  auto p = random_floats(nn::numel(ps), 10, 0.0f, 1.0f);
  const auto m = mask_values(nn::numel(ms), 11);
  nn::Tensor pt = upload(ps, p, "pred"), mt = upload(ms, m, "masks"), gt(ctx(), ps, "grad");
  nn::Tensor vt = upload(ps, std::vector<float>(m.begin(), m.begin() + p.size()), "volume");
  rt::Buffer views = upload_views({5, 0, 2}), loss_p = ctx().buffer(4, rt::MemoryKind::Device, "loss p");
  rt::Buffer loss_v = ctx().buffer(4, rt::MemoryKind::Device, "loss v");
  nn::Tensor gv(ctx(), ps, "grad volume");
  rt::Graph g(ctx());
  nn::projection_loss(g, pt, mt, views, gt, loss_p);
  nn::volume_loss(g, pt, vt, gv, loss_v, {.weight = 0.3f});
  g.run();
  const auto grad_p = ctx().download<float>(gt.buffer()), grad_v = ctx().download<float>(gv.buffer());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const float keep = p[i];
    p[i] = keep + h;
    ctx().upload(pt.buffer(), p);
    g.run();
    const double up_p = loss_of(ctx(), loss_p), up_v = loss_of(ctx(), loss_v);
    p[i] = keep - h;
    ctx().upload(pt.buffer(), p);
    g.run();
    const double down_p = loss_of(ctx(), loss_p), down_v = loss_of(ctx(), loss_v);
    p[i] = keep;
    ASSERT_NEAR(grad_p[i], (up_p - down_p) / (2.0 * h), 1e-5) << i;
    ASSERT_NEAR(grad_v[i], (up_v - down_v) / (2.0 * h), 1e-5) << i;
  }
}

TEST_F(LossesTest, ViewIndexBeyondTheStoredViewsGivesNaN) {
  for (const std::uint32_t side : {3u, 8u}) {  // the storage build, and the CPU build on CPUs
    const nn::Shape ps{1, 2, side, side}, ms{1, 4, side, side};
    nn::Tensor pt = upload(ps, std::vector<float>(nn::numel(ps), 0.5f), "pred"), gt(ctx(), ps, "grad");
    nn::Tensor mt = upload(ms, std::vector<float>(nn::numel(ms), 1.0f), "masks");
    rt::Buffer views = upload_views({1, 4}), loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
    rt::Graph g(ctx());
    nn::projection_loss(g, pt, mt, views, gt, loss);
    g.run();
    EXPECT_TRUE(std::isnan(loss_of(ctx(), loss))) << side;
  }
}

TEST_F(LossesTest, RepeatedReplaysAreBitIdentical) {
  const nn::Shape ps{6, 24, 32, 32}, ms{6, 24, 32, 32};
  std::vector<std::uint32_t> views(24);
  for (std::uint32_t k = 0; k < 24; ++k) views[k] = (k * 7) % 24;
  nn::Tensor pt = upload(ps, random_floats(nn::numel(ps), 12, 0.0f, 1.0f), "pred");
  nn::Tensor mt = upload(ms, mask_values(nn::numel(ms), 13), "masks"), gt(ctx(), ps, "grad");
  rt::Buffer vb = upload_views(views), loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
  rt::Graph g(ctx());
  nn::projection_loss(g, pt, mt, vb, gt, loss);
  g.run();
  const float first = loss_of(ctx(), loss);
  const auto grad = ctx().download<float>(gt.buffer());
  for (int r = 0; r < 5; ++r) {
    g.run();
    const float again = loss_of(ctx(), loss);
    ASSERT_EQ(std::memcmp(&first, &again, 4), 0) << "replay " << r;
    ASSERT_EQ(ctx().download<float>(gt.buffer()), grad) << "replay " << r;
  }
}

// The CPU build (lavapipe's default at these shapes) and the storage build (forced by a
// texel-buffer limit of 1) compute the same gradient bit for bit, accumulating or not; their
// losses are sums in different orders, both within 1e-5 of the reference.
TEST_F(LossesTest, BothBuildsGiveTheSameGradient) {
  rt::Context storage_only(lowered("texel_buffer_elements=1"));
  const nn::Shape ps{2, 3, 16, 16}, ms{2, 5, 16, 16}, vs{2, 1, 16, 16, 16};
  const std::vector<std::uint32_t> views{4, 0, 2};
  const auto p = random_floats(nn::numel(ps), 21, 0.0f, 1.0f), m = mask_values(nn::numel(ms), 22);
  const auto vp = random_floats(nn::numel(vs), 23, 0.0f, 1.0f), vt = mask_values(nn::numel(vs), 24);
  const auto before = random_floats(nn::numel(vs), 25, -0.01f, 0.01f);
  auto run = [&](rt::Context& c) {
    auto put = [&](const nn::Shape& s, const std::vector<float>& x, const char* name) {
      nn::Tensor t(c, s, name);
      c.upload(t.buffer(), x);
      return t;
    };
    nn::Tensor pt = put(ps, p, "pred"), mt = put(ms, m, "masks"), gt(c, ps, "grad");
    nn::Tensor vpt = put(vs, vp, "volume"), vtt = put(vs, vt, "target"), vg = put(vs, before, "volume grad");
    rt::Buffer vb = c.buffer(views.size() * 4, rt::MemoryKind::Device, "views");
    c.upload(vb, views);
    rt::Buffer loss = c.buffer(256 + 4, rt::MemoryKind::Device, "losses");  // 256 apart: any alignment
    rt::Graph g(c);
    nn::projection_loss(g, pt, mt, vb, gt, loss.view(0, 4), {.weight = 1.5f});
    nn::volume_loss(g, vpt, vtt, vg, loss.view(256, 4), {.weight = 0.5f, .accumulate = true});
    g.run();
    const std::vector<float> l = c.download<float>(loss);
    return std::make_tuple(c.download<float>(gt.buffer()), c.download<float>(vg.buffer()),
                           std::vector<float>{l[0], l[64]});
  };
  const auto [g1, v1, l1] = run(ctx());
  const auto [g2, v2, l2] = run(storage_only);
  EXPECT_EQ(g1, g2) << "the projection loss's gradient differs between the builds";
  EXPECT_EQ(v1, v2) << "the volume loss's accumulated gradient differs between the builds";
  std::vector<double> grad(p.size()), vgrad(vp.size());
  const double want_p = nn::projection_loss_reference(to_double(p), ps, m, ms, views, 1.5, grad);
  const double want_v = nn::volume_loss_reference(to_double(vp), 2, vt, 0.5, vgrad);
  for (const auto& l : {l1, l2}) {
    EXPECT_NEAR(l[0], want_p, 1e-5 * want_p);
    EXPECT_NEAR(l[1], want_v, 1e-5 * want_v);
  }
  expect_clean(storage_only);
}

TEST_F(LossesTest, WrongShapesAreRejected) {
  nn::Tensor p(ctx(), {2, 3, 4, 5}, "pred"), m(ctx(), {2, 24, 4, 5}, "masks"), g(ctx(), {2, 3, 4, 5}, "grad");
  nn::Tensor m3(ctx(), {3, 24, 4, 5}, "masks"), flat(ctx(), {120}, "flat"), wrong(ctx(), {2, 3, 5, 4}, "wrong");
  rt::Buffer views = ctx().buffer(8, rt::MemoryKind::Device, "views");
  rt::Buffer views3 = ctx().buffer(12, rt::MemoryKind::Device, "views");
  rt::Buffer loss = ctx().buffer(4, rt::MemoryKind::Device, "loss");
  rt::Graph graph(ctx());
  EXPECT_EQ(error_of([&] { nn::projection_loss(graph, flat, m, views3, g, loss); }),
            "projection_loss: pred has shape [120], expected [B, K, H, W]");
  EXPECT_EQ(error_of([&] { nn::projection_loss(graph, p, m3, views3, g, loss); }),
            "projection_loss: masks have shape [3, 24, 4, 5], expected [2, V, 4, 5]");
  EXPECT_EQ(error_of([&] { nn::projection_loss(graph, p, m, views, g, loss); }),
            "projection_loss: views holds 2 indices, 3 needed (one per projection)");
  EXPECT_EQ(error_of([&] { nn::projection_loss(graph, p, m, views3, wrong, loss); }),
            "projection_loss: grad has shape [2, 3, 5, 4], expected [2, 3, 4, 5]");
  EXPECT_EQ(error_of([&] { nn::projection_loss(graph, p, m, views3, p, loss); }),
            "projection_loss: grad overlaps pred");
  EXPECT_EQ(error_of([&] { nn::volume_loss(graph, p, wrong, g, loss); }),
            "volume_loss: target has shape [2, 3, 5, 4], expected [2, 3, 4, 5]");
  EXPECT_EQ(error_of([&] { nn::volume_loss(graph, p, g, wrong, loss); }),
            "volume_loss: grad has shape [2, 3, 5, 4], expected [2, 3, 4, 5]");
  EXPECT_EQ(error_of([&] { nn::volume_loss(graph, p, m, g, loss.view(0, 2)); }),
            "volume_loss: target has shape [2, 24, 4, 5], expected [2, 3, 4, 5]");
  nn::Tensor t(ctx(), {2, 3, 4, 5}, "target");
  EXPECT_EQ(error_of([&] { nn::volume_loss(graph, p, t, g, loss.view(0, 2)); }),
            "volume_loss: loss holds 0 floats, 1 needed");
}

}  // namespace
}  // namespace ptn::test
