#include "trainer/run/run_log.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "trainer/data/render/image_io.h"
#include "trainer/export/plot.h"

namespace ptn::run {

namespace fs = std::filesystem;

std::vector<LogLine> read_log(const fs::path& path, std::uint64_t up_to) {
  std::vector<LogLine> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("step")) continue;
    LogLine l;
    l.step = j["step"].get<std::uint64_t>();
    if (l.step > up_to) continue;  // logged after the checkpoint we resume from
    auto num = [&](const char* k) { return j.contains(k) && j[k].is_number() ? j[k].get<double>() : NAN; };
    l.loss = num("loss"), l.proj = num("proj"), l.vol = num("vol"), l.val_iou = num("val_iou"),
    l.seconds = num("seconds");
    out.push_back(l);
  }
  return out;
}

namespace {

std::string log_text(const LogLine& l) {
  nlohmann::json j{{"step", l.step}, {"seconds", l.seconds}};
  if (!std::isnan(l.loss)) j["loss"] = l.loss, j["proj"] = l.proj, j["vol"] = l.vol;
  if (!std::isnan(l.val_iou)) j["val_iou"] = l.val_iou;
  return j.dump() + "\n";
}

}  // namespace

void append_log(const fs::path& path, const LogLine& l) {
  std::ofstream out(path, std::ios::app);
  out << log_text(l);
  if (!out) throw std::runtime_error(path.string() + ": cannot write the log");
}

void replace_file(const fs::path& path, const std::string& text) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(path.string() + ": cannot write (" + tmp.string() + ")");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot write: " + ec.message());
}

void rewrite_log(const fs::path& path, const std::vector<LogLine>& lines) {
  std::string text;
  for (const LogLine& l : lines) text += log_text(l);
  replace_file(path, text);
}

void write_loss_curve(const fs::path& path, const std::vector<LogLine>& log) {
  out::PlotSeries loss{"training loss", {}, out::series_color(0), false};
  out::PlotSeries iou{"validation IoU", {}, out::series_color(1), true};
  for (const LogLine& l : log) {
    if (!std::isnan(l.loss)) loss.points.push_back({double(l.step), l.loss});
    if (!std::isnan(l.val_iou)) iou.points.push_back({double(l.step), l.val_iou});
  }
  out::PlotSpec spec;
  spec.title = "PTN training";
  spec.x_label = "step";
  spec.y_label = "loss (log scale)";
  spec.log_y = true;
  spec.series = {loss};
  data::Image image = out::line_plot(spec);
  if (!iou.points.empty()) {  // IoU on its own linear plot below the loss
    out::PlotSpec s2;
    s2.title = "validation IoU (threshold 0.5)";
    s2.x_label = "step";
    s2.y_label = "mean IoU";
    s2.y_min = 0;
    s2.series = {iou};
    const data::Image lower = out::line_plot(s2);
    data::Image both(image.width, image.height + lower.height, 3);
    std::copy(image.pixels.begin(), image.pixels.end(), both.pixels.begin());
    std::copy(lower.pixels.begin(), lower.pixels.end(),
              both.pixels.begin() + static_cast<std::ptrdiff_t>(image.pixels.size()));
    image = std::move(both);
  }
  data::write_png(path, image);
}

}  // namespace ptn::run
