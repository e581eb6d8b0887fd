#include "trainer/run/model_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "runtime/error.h"
#include "trainer/checkpoint/error.h"
#include "trainer/checkpoint/file.h"

namespace ptn::run {
namespace {

std::vector<std::uint64_t> shape64(const nn::Shape& s) { return {s.begin(), s.end()}; }

// Each named part of a flat buffer, downloaded once.
void add_tensors(ckpt::Checkpoint& c, const std::string& prefix, const nn::Parameters& p,
                 const std::vector<float>& flat) {
  for (const auto& e : p.entries()) {
    const std::span<const float> values(flat.data() + e.offset, nn::numel(e.shape));
    c.tensors[prefix + e.name] = ckpt::TensorData::from_f32(values, shape64(e.shape));
  }
}

// Reads the tensors of `p` whose names start with `only` (all with "").
void read_tensors(const ckpt::Checkpoint& c, const std::string& prefix, const nn::Parameters& p,
                  std::vector<float>& flat, const std::string& only = "") {
  for (const auto& e : p.entries()) {
    if (!e.name.starts_with(only)) continue;
    const std::vector<float> v = c.f32(prefix + e.name, shape64(e.shape));
    // A NaN weight need not show in the loss (ReLU can swallow it), so it is caught here.
    const auto bad = std::find_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); });
    if (bad != v.end())
      throw rt::Error("tensor '" + prefix + e.name + "' holds " + std::to_string(*bad) + " at index " +
                      std::to_string(bad - v.begin()) + " (NaN or infinite weights)");
    std::copy(v.begin(), v.end(), flat.begin() + static_cast<std::ptrdiff_t>(e.offset));
  }
}

}  // namespace

ckpt::Checkpoint save_model(rt::Context& context, const nn::PtnModel& model, bool with_adam) {
  return save_parameters(context, model.parameters(), with_adam, model.config().f_dim);
}

ckpt::Checkpoint save_parameters(rt::Context& context, const nn::Parameters& p, bool with_adam, std::uint32_t f_dim) {
  ckpt::Checkpoint c;
  add_tensors(c, "", p, context.download<float>(p.all_values().view));
  if (with_adam) {
    add_tensors(c, "adam.m.", p, context.download<float>(p.all_m().view));
    add_tensors(c, "adam.v.", p, context.download<float>(p.all_v().view));
  }
  c.metadata[kFormatKey] = "ptn-checkpoint 1";
  c.metadata[kFDimKey] = std::to_string(f_dim);
  return c;
}

ckpt::Checkpoint read_model_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw rt::Error(path.string() + ": no such checkpoint");
  if (std::filesystem::is_directory(path, ec))
    throw rt::Error(path.string() + ": is a directory, not a checkpoint file");
  ckpt::Checkpoint c;
  try {
    c = ckpt::read_checkpoint(path);
  } catch (const ckpt::CheckpointError& e) {
    throw rt::Error(std::string("not a checkpoint: ") + e.what());
  }
  checkpoint_f_dim(c, path.string());  // throws for a file without a PTN model
  return c;
}

std::uint32_t checkpoint_f_dim(const ckpt::Checkpoint& c, const std::string& name) {
  const auto it = c.metadata.find(kFormatKey);
  if (it == c.metadata.end()) throw rt::Error(name + ": not a PTN model checkpoint (no '" + kFormatKey + "' metadata)");
  if (it->second != "ptn-checkpoint 1")
    throw rt::Error(name + ": unsupported checkpoint format '" + it->second + "' (this reads 'ptn-checkpoint 1')");
  const std::string& text = c.meta(kFDimKey);
  std::uint32_t f = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), f);
  if (ec != std::errc() || end != text.data() + text.size()) throw rt::Error(name + ": bad f_dim '" + text + "'");
  return f;
}

void load_model(rt::Context& context, nn::PtnModel& model, const ckpt::Checkpoint& c, bool with_adam) {
  load_parameters(context, model.parameters(), c, with_adam);
}

void load_parameters(rt::Context& context, const nn::Parameters& p, const ckpt::Checkpoint& c, bool with_adam) {
  std::vector<float> flat(p.size(), 0.0f);
  read_tensors(c, "", p, flat);
  context.upload(p.all_values().view, flat);
  if (!with_adam) return;
  read_tensors(c, "adam.m.", p, flat);
  context.upload(p.all_m().view, flat);
  read_tensors(c, "adam.v.", p, flat);
  context.upload(p.all_v().view, flat);
}

std::vector<std::string> load_encoder(rt::Context& context, nn::PtnModel& model, const ckpt::Checkpoint& c,
                                      const std::string& name) {
  const std::uint32_t f = checkpoint_f_dim(c, name);
  if (f != model.config().f_dim)
    throw rt::Error(name + ": an encoder of f_dim " + std::to_string(f) + ", this model's is " +
                    std::to_string(model.config().f_dim));
  const nn::Parameters& p = model.parameters();
  std::vector<float> flat = context.download<float>(p.all_values().view);
  try {
    read_tensors(c, "", p, flat, "encoder.");
  } catch (const std::exception& e) {
    throw rt::Error(name + ": " + e.what());
  }
  context.upload(p.all_values().view, flat);
  std::vector<std::string> names;
  for (const auto& e : p.entries())
    if (e.name.starts_with("encoder.")) names.push_back(e.name);
  return names;
}

}  // namespace ptn::run
