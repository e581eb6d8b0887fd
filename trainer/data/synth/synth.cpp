#include "trainer/data/synth/synth.h"

#include <array>
#include <string>

#include "trainer/data/error.h"
#include "trainer/data/synth/family.h"
#include "trainer/data/synth/parts.h"

namespace ptn::data {
namespace {

struct Family {
  std::string_view name;
  Mesh (*build)(const synth::Streams&);
};

constexpr std::array<Family, 18> kFamilies = {{
    {"airplane", synth::airplane},
    {"bench", synth::bench},
    {"cabinet", synth::cabinet},
    {"car", synth::car},
    {"chair", synth::chair},
    {"display", synth::display},
    {"lamp", synth::lamp},
    {"loudspeaker", synth::loudspeaker},
    {"rifle", synth::rifle},
    {"sofa", synth::sofa},
    {"table", synth::table},
    {"telephone", synth::telephone},
    {"vessel", synth::vessel},
    {"bed", synth::bed},
    {"bookshelf", synth::bookshelf},
    {"wardrobe", synth::wardrobe},
    {"motorbike", synth::motorbike},
    {"train", synth::train},
}};

constexpr std::size_t kPaperCount = 13;

constexpr std::array<std::string_view, kFamilies.size()> names() {
  std::array<std::string_view, kFamilies.size()> out{};
  for (std::size_t i = 0; i < kFamilies.size(); ++i) out[i] = kFamilies[i].name;
  return out;
}

constexpr auto kNames = names();

}  // namespace

std::span<const std::string_view> synth_categories() { return kNames; }

std::span<const std::string_view> synth_paper_categories() { return std::span(kNames).first(kPaperCount); }
std::span<const std::string_view> synth_unseen_categories() { return std::span(kNames).subspan(kPaperCount); }

bool is_synth_category(std::string_view category) {
  for (const auto& f : kFamilies) {
    if (f.name == category) return true;
  }
  return false;
}

Mesh synth_object(std::string_view category, std::uint64_t seed) {
  for (const auto& f : kFamilies) {
    if (f.name != category) continue;
    Mesh m = f.build(synth::Streams(f.name, seed));
    // Tubes and wheels are placed by their axes: set the lowest point on the ground.
    const float lowest = bounds(m).lo.y();
    for (auto& v : m.vertices) v.y() -= lowest;
    return m;
  }
  // The name may be anything a user typed: keep the message one short, printable line.
  std::string shown;
  for (const char c : category.substr(0, 40)) shown += (c >= 32 && c < 127) ? c : '?';
  if (category.size() > 40) shown += "...";
  std::string known;
  for (const auto& name : kNames) known += (known.empty() ? "" : ", ") + std::string(name);
  throw DataError("synth: unknown category '" + shown + "' (known: " + known + ")");
}

}  // namespace ptn::data
