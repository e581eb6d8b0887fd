#include "trainer/run/train_cli.h"

namespace ptn::run {

void add_train_options(CLI::App& app, TrainCommandLine& cl) {
  TrainOptions& o = cl.options;
  app.add_option("--config", cl.preset,
                 "preset: paper (f_dim 64, the original's recipe) or small (f_dim 16, for CPUs and CI)")
      ->capture_default_str();
  app.set_config("--config-file", "", "TOML/INI file of options (command-line flags win)");
  app.allow_config_extras(CLI::config_extras_mode::error);  // a misspelt option must not be ignored
  app.add_option("--data", o.data, "dataset directory (train.ptnd, optional val.ptnd)");
  app.add_option("--out", cl.out, "run directory: checkpoints, log.jsonl, loss.png");
  app.add_option("--resume", cl.resume, "continue the run in this directory from its newest checkpoint");
  app.add_option("--loss", o.loss, "proj (PTN-Proj), comb (PTN-Comb) or vol (CNN-Vol)")->capture_default_str();
  app.add_option("--lambda-proj", o.lambda_proj, "projection loss weight (overrides --loss)");
  app.add_option("--lambda-vol", o.lambda_vol, "volume loss weight (overrides --loss)");
  app.add_option("--silhouettes", o.silhouettes, "rendered (masks) or projected (ground-truth volumes)")
      ->capture_default_str();
  app.add_option("--views", o.views, "supervising views: all, narrow, sparse or a list such as 0,3,6")
      ->capture_default_str();
  app.add_option("--init", o.init, "weight initialisation: tf (the TensorFlow PTN's std 0.02) or he (sqrt(2 / fan_in))")
      ->capture_default_str();
  app.add_option("--output-bias", o.output_bias, "initial logit of every voxel (the last layer's bias)")
      ->capture_default_str();
  app.add_option("--encoder", o.encoder,
                 "take the encoder (identity path) from this training or pre-training checkpoint");
  app.add_flag("--freeze-encoder", cl.freeze, "train the decoder only (the encoder as initialised or loaded)");
  app.add_option("--f-dim", o.f_dim, "model width")->capture_default_str();
  app.add_option("--batch", o.batch, "objects per step")->capture_default_str();
  app.add_option("--lr", o.lr, "Adam learning rate")->capture_default_str();
  app.add_option("--weight-decay", o.weight_decay, "weight decay")->capture_default_str();
  app.add_flag("--decoupled-decay", o.decoupled_decay, "AdamW-style decay instead of the original's L2");
  app.add_option("--depth-samples", o.depth_samples, "projector samples along each ray")->capture_default_str();
  cl.steps = app.add_option("--steps", o.steps, "training steps")->capture_default_str();
  app.add_option("--minutes", o.minutes, "stop (with a checkpoint) after this many minutes; 0: no limit")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of initialisation and batch sampling")->capture_default_str();
  app.add_option("--eval-every", o.eval_every, "steps between validation IoU evaluations (0: never)")
      ->capture_default_str();
  app.add_option("--eval-objects", o.eval_objects, "validation objects per evaluation (0: all)")->capture_default_str();
  app.add_option("--checkpoint-every", o.checkpoint_every, "steps between checkpoints")->capture_default_str();
  app.add_option("--log-every", o.log_every, "steps between log lines")->capture_default_str();
  app.add_option("--device", cl.device, "Vulkan device index or name substring (or PTN_DEVICE)");
  app.add_flag("--validation", cl.validation, "Vulkan validation layer with synchronization validation");
}

}  // namespace ptn::run
