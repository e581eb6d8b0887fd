"""The PTN network of nn/ptn_model.cpp as a PyTorch module, with the same state_dict.

  model = PtnModel(f_dim=16)                 # 16: the small config, 64: the paper's
  volume = model(images)                     # [n, 3, 64, 64] in [-1, 1] -> [n, 32, 32, 32]

The parameter names, shapes and layouts are those of our checkpoints (docs/training.md,
"The model"): encoder.conv1 .. conv3 (Conv2d 5x5, stride 2, pad 2), encoder.fc1, fc2,
identity (Linear), decoder.fc (Linear, reshaped to 8f x 3^3), decoder.deconv1 .. deconv3
(ConvTranspose3d, weights [in, out, k, k, k]); ReLU after every layer but the last, whose
sigmoid gives occupancy probabilities. The volume's axes are [D, H, W] in the frame of
docs/camera.md, as in ptn-predict's .npy. The viewpoint head of encoder pre-training
(encoder.viewpoint) is not part of it.
"""
import numpy as np
import torch
import torch.nn.functional as F

__all__ = ["PtnModel", "IMAGE_SIZE", "VOXELS", "images_from_rgb"]

IMAGE_SIZE, VOXELS = 64, 32


def _check_f_dim(f_dim):
    # nn::ModelConfig::validate: 3f/2 channels must be whole.
    if isinstance(f_dim, bool) or not isinstance(f_dim, int) or f_dim < 2 or f_dim % 2 or f_dim > 256:
        raise ValueError(f"model width f_dim {f_dim!r}: must be even, from 2 to 256")


class PtnModel(torch.nn.Module):
    """Encoder (image -> 8f identity code) and decoder (code -> 32^3 volume) of width f_dim,
    the original Torch decoder sizes 3 -> 6 -> 15 -> 32. `device` and `dtype` go to every
    layer (device="meta" gives the shapes without memory). Layers start at PyTorch's default
    initialisation; load weights with load_state_dict or ptn_torch.load_checkpoint."""

    def __init__(self, f_dim, device=None, dtype=None):
        super().__init__()
        _check_f_dim(f_dim)
        self.f_dim = f = f_dim
        kw = dict(device=device, dtype=dtype)
        # Created in this order: the default initialisation draws from torch's global
        # generator layer by layer, and benchmarks/ptn_torch.py relies on that stream.
        self.encoder = torch.nn.ModuleDict(dict(
            conv1=torch.nn.Conv2d(3, f, 5, 2, 2, **kw),
            conv2=torch.nn.Conv2d(f, 2 * f, 5, 2, 2, **kw),
            conv3=torch.nn.Conv2d(2 * f, 4 * f, 5, 2, 2, **kw),
            fc1=torch.nn.Linear(4 * f * 64, 16 * f, **kw),
            fc2=torch.nn.Linear(16 * f, 16 * f, **kw),
            identity=torch.nn.Linear(16 * f, 8 * f, **kw)))
        self.decoder = torch.nn.ModuleDict(dict(
            fc=torch.nn.Linear(8 * f, 8 * f * 27, **kw),
            deconv1=torch.nn.ConvTranspose3d(8 * f, 4 * f, 4, 1, 0, **kw),
            deconv2=torch.nn.ConvTranspose3d(4 * f, 3 * f // 2, 5, 2, 0, **kw),
            deconv3=torch.nn.ConvTranspose3d(3 * f // 2, 1, 6, 2, 1, **kw)))

    def encode(self, images):
        """Images [n, 3, 64, 64] in [-1, 1] -> the identity code [n, 8 f_dim] (after its ReLU)."""
        e = self.encoder
        h = F.relu(e.conv3(F.relu(e.conv2(F.relu(e.conv1(images))))))
        return F.relu(e.identity(F.relu(e.fc2(F.relu(e.fc1(h.flatten(1)))))))

    def decode(self, code):
        """Identity codes [n, 8 f_dim] -> occupancy probabilities [n, 1, 32, 32, 32]."""
        d = self.decoder
        h = F.relu(d.fc(code)).view(-1, 8 * self.f_dim, 3, 3, 3)
        return torch.sigmoid(d.deconv3(F.relu(d.deconv2(F.relu(d.deconv1(h))))))

    def forward(self, images):
        """Images [n, 3, 64, 64] in [-1, 1] (value / 255 * 2 - 1; images_from_rgb) ->
        occupancy probabilities [n, 32, 32, 32], axes [D, H, W]: ptn-predict's volume."""
        if images.dim() != 4 or tuple(images.shape[1:]) != (3, IMAGE_SIZE, IMAGE_SIZE):
            raise ValueError(f"images of shape {list(images.shape)}: expected [n, 3, 64, 64]")
        return self.decode(self.encode(images))[:, 0]

    def extra_repr(self):
        return f"f_dim={self.f_dim}"


def images_from_rgb(rgb):
    """uint8 RGB images [n, 64, 64, 3] (or one [64, 64, 3]), rows top first as stored in
    a .ptnd dataset or a PNG, -> the model's float32 input [n, 3, 64, 64], computed as
    trainer/infer/input.cpp does (float(value) / 255 * 2 - 1, rounded to float32 at each
    step), so that both sides see the same bits."""
    a = np.asarray(rgb)
    if a.ndim == 3:
        a = a[None]
    if a.dtype != np.uint8 or a.ndim != 4 or a.shape[1:] != (IMAGE_SIZE, IMAGE_SIZE, 3):
        raise ValueError(f"images {a.dtype} {list(a.shape)}: expected uint8 [n, 64, 64, 3]")
    x = a.astype(np.float32) / np.float32(255) * np.float32(2) - np.float32(1)
    return torch.from_numpy(np.ascontiguousarray(x.transpose(0, 3, 1, 2)))
