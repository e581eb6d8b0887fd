"""Our checkpoints (trainer/run/model_io.*) to and from PyTorch modules.

  model = load_checkpoint("runs/chairs/step-00001000.safetensors")   # PtnModel, weights loaded
  model.skipped_tensors        # ('adam.m.decoder.deconv1.bias', ..., 'train.rng', 'train.step')
  save_checkpoint(model, "tuned.safetensors")    # for ptn-predict, ptn-eval, ptn-train --encoder

A model checkpoint is safetensors with metadata "ptn.format" = "ptn-checkpoint 1" and
"ptn.f_dim" (the width), and the parameters as F32 under their state_dict names. ptn-train
adds Adam's moments (adam.m.<name>, adam.v.<name>), train.step, train.rng (U64) and its
options ("ptn.train_options"); ptn-pretrain writes the encoder with a viewpoint head, a
rotator, a mixer and two image decoders, and no decoder.* tensors.
"""
import logging

import numpy as np
import torch

from . import safetensors
from .model import PtnModel

__all__ = ["CheckpointError", "FORMAT_KEY", "FORMAT", "F_DIM_KEY", "checkpoint_f_dim", "load_checkpoint",
           "save_checkpoint"]

FORMAT_KEY, FORMAT, F_DIM_KEY = "ptn.format", "ptn-checkpoint 1", "ptn.f_dim"
PRETRAIN_OPTIONS_KEY = "ptn.pretrain_options"

log = logging.getLogger(__name__)


class CheckpointError(ValueError):
    """A file that holds no PTN model this can load, or a module that cannot be saved as one."""


def checkpoint_f_dim(metadata, name="checkpoint"):
    """The width a checkpoint's metadata declares, checked as run::checkpoint_f_dim does."""
    if FORMAT_KEY not in metadata:
        raise CheckpointError(f"{name}: not a PTN model checkpoint (no '{FORMAT_KEY}' metadata)")
    if metadata[FORMAT_KEY] != FORMAT:
        raise CheckpointError(f"{name}: unsupported checkpoint format '{metadata[FORMAT_KEY]}' (this reads '{FORMAT}')")
    text = metadata.get(F_DIM_KEY)
    if text is None:
        raise CheckpointError(f"{name}: no '{F_DIM_KEY}' metadata")
    if not (text.isascii() and text.isdigit()) or int(text) >= 2**32:
        raise CheckpointError(f"{name}: bad f_dim '{text}'")
    return int(text)


def _expected_shapes(f_dim):
    return {k: tuple(v.shape) for k, v in PtnModel(f_dim, device="meta").state_dict().items()}


def _parameter(tensors, key, shape, name):
    """Tensor `key` as float32, checked as run::read_tensors checks it (dtype, shape, finite)."""
    if key not in tensors:
        raise CheckpointError(f"{name}: no tensor '{key}'")
    a = tensors[key]
    if a.dtype != np.float32:
        raise CheckpointError(f"{name}: tensor '{key}' is {a.dtype}, expected F32")
    if tuple(a.shape) != shape:
        raise CheckpointError(f"{name}: tensor '{key}' has shape {list(a.shape)}, expected {list(shape)}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        raise CheckpointError(f"{name}: tensor '{key}' holds {a.reshape(-1)[bad[0]]} at index {bad[0]} "
                              "(NaN or infinite weights)")
    return torch.from_numpy(np.array(a, dtype=np.float32))  # a copy, owned by the module


def load_checkpoint(path, encoder_only=False):
    """The PtnModel of a checkpoint of ptn-train (or save_checkpoint), at its f_dim, weights
    loaded with strict=True, in eval mode on the CPU.

    Every tensor that is not a model parameter (Adam's moments, train.step, train.rng, any
    other) is skipped: their names, sorted, are in the returned module's `skipped_tensors`
    and logged at INFO level on the logger "ptn_torch.checkpoint".

    A checkpoint of ptn-pretrain holds an encoder only: it raises CheckpointError saying so,
    unless encoder_only=True, which (as ptn-train --encoder) loads the encoder.* parameters
    strictly and leaves the decoder at PyTorch's default initialisation; the decoder's names
    are then in `untrained_parameters`. encoder_only=True takes a ptn-train checkpoint's
    encoder the same way and skips its decoder.* tensors.
    """
    name = str(path)
    try:
        tensors, metadata = safetensors.read(path)
    except safetensors.SafetensorsError as e:
        raise CheckpointError(f"not a checkpoint: {e}") from None
    f_dim = checkpoint_f_dim(metadata, name)
    try:
        shapes = _expected_shapes(f_dim)
    except ValueError as e:
        raise CheckpointError(f"{name}: {e}") from None
    encoder_alone = "encoder.conv1.weight" in tensors and not any(k.startswith("decoder.") for k in tensors)
    if not encoder_only and (PRETRAIN_OPTIONS_KEY in metadata or encoder_alone):
        raise CheckpointError(f"{name}: holds an encoder and no decoder (a ptn-pretrain checkpoint); "
                              "load_checkpoint(path, encoder_only=True) takes its encoder")
    wanted = [k for k in shapes if k.startswith("encoder.")] if encoder_only else list(shapes)
    state = {k: _parameter(tensors, k, shapes[k], name) for k in wanted}

    if encoder_only:
        model = PtnModel(f_dim)
        model.encoder.load_state_dict({k[len("encoder."):]: v for k, v in state.items()}, strict=True)
        model.untrained_parameters = tuple(k for k in shapes if k not in state)
    else:
        # Every parameter comes from the file: no default initialisation to compute, and
        # torch's global generator is left as it was.
        model = PtnModel(f_dim, device="meta").to_empty(device="cpu")
        model.load_state_dict(state, strict=True)
        model.untrained_parameters = ()
    model.skipped_tensors = tuple(sorted(k for k in tensors if k not in state))
    model.checkpoint_metadata = dict(metadata)
    if model.skipped_tensors:
        log.info("%s: skipped %d tensors that are not %s: %s", name, len(model.skipped_tensors),
                 "encoder parameters" if encoder_only else "model parameters", ", ".join(model.skipped_tensors))
    return model.eval()


def save_checkpoint(module, path):
    """Writes `module`'s parameters (a PtnModel, or any module with its state_dict names and
    shapes) as a model checkpoint that ptn-predict, ptn-eval and ptn-train --encoder take:
    every state_dict tensor as F32 (converted from any dtype or device), and exactly the
    metadata they read, "ptn.format" and "ptn.f_dim". No optimizer state: it is no run to
    --resume. Atomic, as ours: PATH.tmp, fsynced, renamed. Raises CheckpointError for
    names or shapes that are not the model's, or weights that are not finite."""
    state = module.state_dict()
    if "encoder.conv1.weight" not in state:
        raise CheckpointError(f"{path}: the module has no 'encoder.conv1.weight': not a PTN model")
    f_dim = int(state["encoder.conv1.weight"].shape[0])
    if getattr(module, "f_dim", f_dim) != f_dim:
        raise CheckpointError(f"{path}: f_dim {module.f_dim}, but encoder.conv1 has {f_dim} output channels")
    try:
        shapes = _expected_shapes(f_dim)
    except ValueError as e:
        raise CheckpointError(f"{path}: {e}") from None
    missing, extra = sorted(set(shapes) - set(state)), sorted(set(state) - set(shapes))
    if missing or extra:
        raise CheckpointError(f"{path}: not the PTN model's state_dict at f_dim {f_dim}: "
                              f"missing {missing}, unexpected {extra}")
    arrays = {}
    for key, shape in shapes.items():
        t = state[key]
        if tuple(t.shape) != shape:
            raise CheckpointError(f"{path}: tensor '{key}' has shape {list(t.shape)}, expected {list(shape)}")
        a = t.detach().to(device="cpu", dtype=torch.float32).contiguous().numpy()
        bad = np.flatnonzero(~np.isfinite(a))
        if bad.size:  # ptn-predict and ptn-eval would refuse the file
            raise CheckpointError(f"{path}: tensor '{key}' holds {a.reshape(-1)[bad[0]]} at index {bad[0]} "
                                  "(NaN or infinite weights)")
        arrays[key] = a
    safetensors.write(path, arrays, {FORMAT_KEY: FORMAT, F_DIM_KEY: str(f_dim)})
