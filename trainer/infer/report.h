// What ptn-eval writes: a table for the terminal, the per-view CSV and plot, and a JSON
// file with every number.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "nn/camera.h"
#include "trainer/data/image.h"
#include "trainer/infer/tally.h"

namespace ptn::infer {

// What the numbers were measured on, for the JSON file.
struct EvalInfo {
  std::string checkpoint, dataset, split;
  std::uint32_t f_dim = 0;
  std::uint64_t objects = 0, inputs = 0;  // objects of the split evaluated, x their views
  std::uint64_t nn_candidates = 0;        // training (object, view) pairs the neighbours come from
  float threshold = 0.5f;
  std::vector<std::string> checkpoints;  // every model evaluated (checkpoint: the first)
  std::string baselines_from;            // the dataset whose train split the baselines come from
  std::vector<std::uint32_t> nn_views;   // the views the neighbours' training pairs are seen from
};

// Mean IoU per method (rows): overall and per category (columns), with instance counts.
std::string iou_table(const IouTally& tally);
// The same as a markdown table, with each method's description below it.
std::string iou_markdown(const IouTally& tally);

// CSV "view,azimuth,<method>,...": one row per input view, mean IoU of each method.
std::string view_csv(const IouTally& tally, const std::vector<nn::View>& views);

// Line plot of each method's mean IoU against the input view's azimuth.
data::Image view_plot(const IouTally& tally, const std::vector<nn::View>& views);

// Every number as JSON: info, and per method its description, mean, per category and per view.
std::string eval_json(const IouTally& tally, const std::vector<nn::View>& views, const EvalInfo& info);

// Writes text to a file; InferError naming the path if it cannot.
void write_text(const std::filesystem::path& path, const std::string& text);

}  // namespace ptn::infer
