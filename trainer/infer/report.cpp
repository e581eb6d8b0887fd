#include "trainer/infer/report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <span>

#include "trainer/export/file_bytes.h"
#include "trainer/export/plot.h"
#include "trainer/infer/error.h"

namespace ptn::infer {
namespace {

std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

// JSON null for NaN (no instances), the value otherwise.
nlohmann::json number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

// The categories with instances, in table order.
std::vector<std::uint32_t> present_categories(const IouTally& tally) {
  std::vector<std::uint32_t> cats;
  for (std::uint32_t c = 0; c < tally.categories().size(); ++c)
    if (!tally.methods().empty() && tally.category_count(0, c) > 0) cats.push_back(c);
  return cats;
}

}  // namespace

std::string iou_table(const IouTally& tally) {
  const std::vector<std::uint32_t> cats = present_categories(tally);
  std::size_t name_width = 6;
  for (const Method& m : tally.methods()) name_width = std::max(name_width, m.name.size());
  std::vector<std::size_t> widths;
  std::string line = std::string("method") + std::string(name_width - 6, ' ') + "  " + pad("mean", 8);
  for (std::uint32_t c : cats) {
    widths.push_back(std::max<std::size_t>(8, tally.categories()[c].size()));
    line += "  " + pad(tally.categories()[c], widths.back());
  }
  std::string out = line + "\n";
  for (std::size_t m = 0; m < tally.methods().size(); ++m) {
    const std::string& name = tally.methods()[m].name;
    line = name + std::string(name_width - name.size(), ' ') + "  " + pad(fixed(tally.mean(m), 4), 8);
    for (std::size_t i = 0; i < cats.size(); ++i)
      line += "  " + pad(fixed(tally.category_mean(m, cats[i]), 4), widths[i]);
    out += line + "\n";
  }
  std::string counts = "instances";
  counts += std::string(std::max(name_width, counts.size()) - counts.size() + 2, ' ');
  counts += pad(std::to_string(tally.methods().empty() ? 0 : tally.count(0)), 8);
  for (std::size_t i = 0; i < cats.size(); ++i)
    counts += "  " + pad(std::to_string(tally.category_count(0, cats[i])), widths[i]);
  return out + counts + "\n";
}

std::string iou_markdown(const IouTally& tally) {
  const std::vector<std::uint32_t> cats = present_categories(tally);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on chains of operator+.
  const auto cell = [](std::string& line, const std::string& text) { line.append(" ").append(text).append(" |"); };
  std::string out = "| method | mean IoU |", rule = "|---|---:|";
  for (std::uint32_t c : cats) {
    cell(out, tally.categories()[c]);
    rule.append("---:|");
  }
  out.append("\n").append(rule).append("\n");
  for (std::size_t m = 0; m < tally.methods().size(); ++m) {
    out.append("|");
    cell(out, tally.methods()[m].name);
    cell(out, fixed(tally.mean(m), 4));
    for (std::uint32_t c : cats) cell(out, fixed(tally.category_mean(m, c), 4));
    out.append("\n");
  }
  out.append("|");
  cell(out, "instances");
  cell(out, std::to_string(tally.methods().empty() ? 0 : tally.count(0)));
  for (std::uint32_t c : cats) cell(out, std::to_string(tally.category_count(0, c)));
  out.append("\n\n");
  for (const Method& m : tally.methods())
    out.append("- `").append(m.name).append("`: ").append(m.description).append("\n");
  return out;
}

std::string view_csv(const IouTally& tally, const std::vector<nn::View>& views) {
  std::string out = "view,azimuth";
  for (const Method& m : tally.methods()) {
    out += ',';
    out += m.name;
  }
  out += "\n";
  for (std::uint32_t v = 0; v < tally.views() && v < views.size(); ++v) {
    out += std::to_string(v);
    out += ',';
    out += fixed(views[v].azimuth, 2);
    for (std::size_t m = 0; m < tally.methods().size(); ++m) {
      const double x = tally.view_mean(m, v);
      out += ',';
      if (!std::isnan(x)) out += fixed(x, 6);
    }
    out += "\n";
  }
  return out;
}

data::Image view_plot(const IouTally& tally, const std::vector<nn::View>& views) {
  out::PlotSpec spec;
  spec.title = "IoU against input azimuth";
  spec.x_label = "azimuth (degrees)";
  spec.y_label = "mean IoU at 0.5";
  spec.y_min = 0.0;
  spec.y_max = 1.0;
  for (std::size_t m = 0; m < tally.methods().size(); ++m) {
    out::PlotSeries s;
    s.name = tally.methods()[m].name;
    s.color = out::series_color(m);
    s.markers = true;
    for (std::uint32_t v = 0; v < tally.views() && v < views.size(); ++v)
      s.points.push_back({views[v].azimuth, tally.view_mean(m, v)});  // NaN points are skipped
    spec.series.push_back(std::move(s));
  }
  return out::line_plot(spec);
}

std::string eval_json(const IouTally& tally, const std::vector<nn::View>& views, const EvalInfo& info) {
  nlohmann::ordered_json j;
  j["checkpoint"] = info.checkpoint;
  j["checkpoints"] = info.checkpoints;
  j["dataset"] = info.dataset;
  j["baselines_from"] = info.baselines_from;
  j["split"] = info.split;
  j["f_dim"] = info.f_dim;
  j["objects"] = info.objects;
  j["inputs"] = info.inputs;
  j["threshold"] = info.threshold;
  j["nn_candidates"] = info.nn_candidates;
  j["nn_views"] = info.nn_views;
  nlohmann::ordered_json methods = nlohmann::ordered_json::object();
  for (std::size_t m = 0; m < tally.methods().size(); ++m) {
    nlohmann::ordered_json e;
    e["description"] = tally.methods()[m].description;
    e["mean_iou"] = number(tally.mean(m));
    e["instances"] = tally.count(m);
    nlohmann::ordered_json cats = nlohmann::ordered_json::object();
    for (std::uint32_t c = 0; c < tally.categories().size(); ++c)
      if (tally.category_count(m, c) > 0)
        cats[tally.categories()[c]] = {{"mean_iou", number(tally.category_mean(m, c))},
                                       {"instances", tally.category_count(m, c)}};
    e["per_category"] = cats;
    nlohmann::ordered_json per_view = nlohmann::ordered_json::array();
    for (std::uint32_t v = 0; v < tally.views() && v < views.size(); ++v)
      per_view.push_back({{"view", v},
                          {"azimuth", views[v].azimuth},
                          {"elevation", views[v].elevation},
                          {"mean_iou", number(tally.view_mean(m, v))},
                          {"instances", tally.view_count(m, v)}});
    e["per_view"] = per_view;
    methods[tally.methods()[m].name] = e;
  }
  j["methods"] = methods;
  return j.dump(2) + "\n";
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  try {
    out::write_file_bytes(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
  } catch (const std::exception& e) {
    throw InferError(e.what());
  }
}

}  // namespace ptn::infer
