"""A reader of our dataset files (.ptnd, docs/dataset.md) into NumPy arrays, NumPy only.

  d = read_ptnd("data/chairs/test.ptnd")
  d["images"]     # uint8 [objects, views, 64, 64, 3]
  d["volumes"]    # uint8 [objects, 32, 32, 32] (0 or 1), axes [D, H, W]

The checksums are not verified: ptn-data writes them and ptn-train checks them.
"""
import struct

import numpy as np

__all__ = ["read_ptnd"]


def read_ptnd(path):
    """images [n, K, H, W, 3], masks [n, K, Hm, Wm], volumes [n, N, N, N], each object's index
    into category_names, the K (azimuth, elevation) views and the camera of the file at `path`."""
    buf = np.memmap(path, dtype=np.uint8, mode="r")
    header = "<8sIIQQQ8I4dII"
    if buf.size < struct.calcsize(header) or bytes(buf[:8]) != b"PTND\r\n\x1a\n":
        raise ValueError(f"{path}: not a PTN dataset file (.ptnd, docs/dataset.md)")
    (_, version, _, count, index_offset, _, W, H, C, Wm, Hm, N, K, category_count,
     focal, distance, near, far, _, _) = struct.unpack_from(header, buf, 0)
    if version != 1:
        raise ValueError(f"{path}: .ptnd version {version}; this reads version 1")
    index = np.frombuffer(buf, count=count, offset=index_offset, dtype=np.dtype([
        ("offset", "<u8"), ("size", "<u8"), ("category", "<u4"), ("crc", "<u4"),
        ("id_len", "<u4"), ("source_len", "<u4")]))
    pad8 = lambda n: (n + 7) & ~7
    images, masks, volumes = [], [], []
    for e in index:
        i = int(e["offset"]) + 16 + pad8(int(e["id_len"]) + int(e["source_len"]))
        m = i + pad8(K * H * W * C)
        v = m + pad8(K * Hm * Wm)
        images.append(buf[i:m].reshape(K, H, W, C)[..., :3])
        masks.append(buf[m:m + K * Hm * Wm].reshape(K, Hm, Wm))
        volumes.append(np.unpackbits(buf[v:v + (N**3 + 7) // 8], bitorder="little")[:N**3].reshape(N, N, N))
    views = np.frombuffer(buf, "<f8", 2 * K, 112).reshape(K, 2)
    names, at = [], 112 + 16 * K  # the category table: u32 length, then the name's bytes
    for _ in range(category_count):
        n = struct.unpack_from("<I", buf, at)[0]
        names.append(bytes(buf[at + 4:at + 4 + n]).decode())
        at += 4 + n
    camera = dict(focal=focal, distance=distance, near=near, far=far)
    return dict(images=np.stack(images), masks=np.stack(masks), volumes=np.stack(volumes),
                categories=index["category"].copy(), category_names=names, views=views, camera=camera)
