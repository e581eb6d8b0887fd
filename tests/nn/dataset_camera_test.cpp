// Camera consistency between the data pipeline and the projector: a rendered mask of a
// view must line up with the projection of the object's voxels from that view
// (issue: mean IoU >= 0.9 on the procedural set), and a mirrored, rotated or offset
// camera must fail that bar. This is what makes masks usable as PTN-Proj targets.
#include <algorithm>

#include "nn/perspective_projection.h"
#include "tests/vk_test.h"
#include "trainer/data/mesh/normalize.h"
#include "trainer/data/mesh/voxelize.h"
#include "trainer/data/render/render.h"
#include "trainer/data/synth/synth.h"

namespace ptn::test {
namespace {

constexpr std::uint32_t kN = 32, kViews = 24;
// Depth samples: with 32, samples lie up to 3.5 voxels apart at the far side of the
// contained camera's range and skip thin parts (mean IoU 0.87 instead of 0.91).
constexpr std::uint32_t kDepth = 64;

// One object: its voxels as floats and its 24 masks at the projector's resolution.
struct Object {
  std::vector<float> volume;
  std::vector<data::Image> masks;
};

// How a wrong pipeline would differ from the projector's camera.
enum class Fault { Mirrored, Rotated, Offset };

// The masks of `o` as a left-handed camera (image x flipped) or one shifted two pixels right
// would make them.
Object moved(const Object& o, Fault fault) {
  Object out{o.volume, {}};
  for (const data::Image& m : o.masks) {
    data::Image shifted(m.width, m.height, 1, 0);
    for (std::uint32_t i = 0; i < m.height; ++i)
      for (std::uint32_t j = 0; j < m.width; ++j) {
        const std::int64_t from = fault == Fault::Mirrored ? m.width - 1 - j : std::int64_t{j} - 2;
        if (from >= 0) *shifted.at(i, j) = *m.at(i, static_cast<std::uint32_t>(from));
      }
    out.masks.push_back(std::move(shifted));
  }
  return out;
}

// One object, its masks rendered from the projector's views or, rotated, each off by 15
// degrees of azimuth (one view).
Object make_object(std::string_view category, std::uint64_t seed, bool rotated) {
  data::Mesh mesh = data::synth_object(category, seed);
  data::normalize_mesh(mesh);
  const data::Volume v = data::voxelize(mesh, kN);
  Object o{std::vector<float>(v.voxels.begin(), v.voxels.end()), {}};
  data::RenderOptions r;
  r.image_size = 0;
  r.mask_size = kN;
  const nn::Camera camera = nn::camera_preset();
  for (nn::View view : nn::view_set(kViews)) {
    if (rotated) view.azimuth += 15.0;
    o.masks.push_back(data::render_view(mesh, camera, view, r).mask);
  }
  return o;
}

class DatasetCamera : public VkTest {
 protected:
  // Mean over objects and views of IoU(projection > 0.5, mask > 0.5).
  double mean_iou(const std::vector<Object>& objects) {
    const auto B = static_cast<std::uint32_t>(objects.size());
    const nn::Camera camera = nn::camera_preset();
    const nn::SamplingGrid grid = nn::sampling_grid(camera, kDepth, kN, kN);
    std::vector<float> volumes;
    for (const Object& o : objects) volumes.insert(volumes.end(), o.volume.begin(), o.volume.end());
    const auto views = nn::view_set(kViews);
    nn::Tensor volume = upload({B, 1, kN, kN, kN}, volumes, "volume");
    nn::Tensor cameras = upload({B, kViews, 4, 4}, nn::projection_cameras(camera, views, B), "cameras");
    nn::Tensor silhouettes(ctx(), {B, kViews, kN, kN}, "silhouettes");
    rt::Buffer argmax = ctx().buffer(std::size_t{B} * kViews * kN * kN * 4, rt::MemoryKind::Device, "argmax");
    rt::Graph g(ctx());
    nn::perspective_projection_forward(g, volume, cameras, grid, silhouettes, argmax);
    g.run();
    const auto s = ctx().download<float>(silhouettes.buffer());
    double sum = 0;
    for (std::uint32_t b = 0; b < B; ++b)
      for (std::uint32_t k = 0; k < kViews; ++k) {
        std::size_t both = 0, any = 0;
        for (std::uint32_t p = 0; p < kN * kN; ++p) {
          const bool proj = s[(std::size_t{b} * kViews + k) * kN * kN + p] > 0.5f;
          const bool mask = objects[b].masks[k].pixels[p] > 127;
          both += proj && mask;
          any += proj || mask;
        }
        sum += any ? double(both) / double(any) : 1.0;
      }
    return sum / (double(B) * kViews);
  }

  std::vector<Object> objects(bool rotated) {
    std::vector<Object> out;
    for (std::string_view c : data::synth_categories())
      for (std::uint64_t seed : {3u, 4u}) out.push_back(make_object(c, seed, rotated));
    return out;
  }
};

TEST_F(DatasetCamera, RenderedMasksMatchProjectedVoxels) {
  const double iou = mean_iou(objects(false));
  std::printf("mean IoU of rendered masks and projected voxels: %.4f\n", iou);
  EXPECT_GE(iou, 0.9);
}

TEST_F(DatasetCamera, AWrongCameraFails) {
  const std::vector<Object> right = objects(false), rotated = objects(true);
  for (Fault f : {Fault::Mirrored, Fault::Rotated, Fault::Offset}) {
    std::vector<Object> wrong = rotated;
    if (f != Fault::Rotated)
      std::transform(right.begin(), right.end(), wrong.begin(), [f](const Object& o) { return moved(o, f); });
    const double iou = mean_iou(wrong);
    std::printf("fault %d: mean IoU %.4f\n", static_cast<int>(f), iou);
    EXPECT_LT(iou, 0.9) << "fault " << static_cast<int>(f);
  }
}

}  // namespace
}  // namespace ptn::test
