"""ptn_torch: this project's PTN model in PyTorch, and our checkpoints both ways (docs/interop.md).

  import ptn_torch
  model = ptn_torch.load_checkpoint("runs/chairs/step-00001000.safetensors")
  volume = model(ptn_torch.images_from_rgb(rgb))     # uint8 [n, 64, 64, 3] -> [n, 32, 32, 32]
  ptn_torch.save_checkpoint(model, "tuned.safetensors")   # ptn-predict / ptn-eval / --encoder

Standard library, NumPy and PyTorch only; safetensors files are read and written by the
package's own `ptn_torch.safetensors`.
"""
from . import safetensors
from .dataset import read_ptnd
from .checkpoint import CheckpointError, checkpoint_f_dim, load_checkpoint, save_checkpoint
from .model import IMAGE_SIZE, VOXELS, PtnModel, images_from_rgb

__all__ = ["safetensors", "read_ptnd", "CheckpointError", "checkpoint_f_dim", "load_checkpoint", "save_checkpoint",
           "IMAGE_SIZE", "VOXELS", "PtnModel", "images_from_rgb"]
