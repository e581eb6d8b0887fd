"""The safetensors format with NumPy only, as trainer/checkpoint/ reads and writes it.

A file is an 8-byte little-endian header length N, N bytes of JSON header (tensor name ->
{"dtype", "shape", "data_offsets": [begin, end]}, and an optional "__metadata__" map of
strings to strings), padded with spaces to a multiple of 8, then the tensors' bytes.

  tensors, metadata = read(path)        # {name: np.ndarray}, {key: str}
  write(path, tensors, metadata)        # atomic: a temporary file, fsynced, then renamed

The reader checks what trainer/checkpoint/parse.cpp checks (header length and bounds,
strict JSON without duplicate keys, known dtypes, shapes against byte counts, data tiled
exactly by the tensors) and raises SafetensorsError naming the file. The writer lays a file
out as trainer/checkpoint/encode.cpp and the reference writer do (data by descending
alignment, then name; compact JSON; space padding), so that the same contents give the
same bytes. Dtypes: those the project knows (BOOL U8 I8 F16 BF16 I32 U32 F32 F64 I64 U64);
NumPy has no bfloat16, so BF16 is read widened to float32 (exactly) and cannot be written.
"""
import json
import os

import numpy as np

__all__ = ["SafetensorsError", "DTYPES", "MAX_HEADER_BYTES", "loads", "dumps", "read", "write"]

# Headers beyond this are rejected, as the reference reader and ours do.
MAX_HEADER_BYTES = 100_000_000

# name: (NumPy dtype, the reference implementation's order). The writer sorts by descending
# order, then name, so that every tensor starts at a multiple of its element size.
_DTYPES = {
    "BOOL": (np.dtype("?"), 0),
    "U8": (np.dtype("u1"), 1),
    "I8": (np.dtype("i1"), 2),
    "F16": (np.dtype("<f2"), 7),
    "BF16": (np.dtype("<u2"), 8),  # raw bits; read() widens them to float32
    "I32": (np.dtype("<i4"), 9),
    "U32": (np.dtype("<u4"), 10),
    "F32": (np.dtype("<f4"), 11),
    "F64": (np.dtype("<f8"), 12),
    "I64": (np.dtype("<i8"), 13),
    "U64": (np.dtype("<u8"), 14),
}
DTYPES = tuple(_DTYPES)
_BY_NUMPY = {np.dtype(d).newbyteorder("<") if np.dtype(d).itemsize > 1 else np.dtype(d): name
             for name, (d, _) in _DTYPES.items() if name != "BF16"}
_U64_MAX = (1 << 64) - 1


class SafetensorsError(ValueError):
    """A file that is not valid safetensors, or contents that cannot be written as one."""


def _quote(s):
    return repr(s) if len(s) <= 80 else repr(s[:80]) + "..."


def _unsigned(v):
    # JSON integers only: Python's bool is an int, and a float such as 2.0 is not one here.
    return isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= _U64_MAX


def _no_duplicates(pairs):
    seen = {}
    for key, value in pairs:
        if key in seen:
            raise SafetensorsError(f"duplicate key {_quote(key)}")
        seen[key] = value
    return seen


def _reject_constant(name):
    raise SafetensorsError(f"header is not valid JSON: {name} is not a JSON value")


def _parse_header(text):
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_reject_constant)
    except json.JSONDecodeError as e:
        raise SafetensorsError(f"header is not valid JSON (byte {e.pos}): {e.msg}") from None
    except RecursionError:
        raise SafetensorsError("header nests deeper than a safetensors header") from None


def _entry(key, v, data_size):
    what = f"tensor {_quote(key)}"
    if not isinstance(v, dict):
        raise SafetensorsError(f"{what}: entry is {type(v).__name__}, expected an object")
    for field in v:
        if field not in ("dtype", "shape", "data_offsets"):
            raise SafetensorsError(f"{what}: unknown field {_quote(field)}")
    for field in ("dtype", "shape", "data_offsets"):
        if field not in v:
            raise SafetensorsError(f"{what}: no '{field}'")
    dtype = v["dtype"]
    if not isinstance(dtype, str):
        raise SafetensorsError(f"{what}: dtype is {type(dtype).__name__}, expected a string")
    if dtype not in _DTYPES:
        raise SafetensorsError(f"{what}: unknown dtype {_quote(dtype)} (known: {' '.join(DTYPES)})")
    shape = v["shape"]
    if not isinstance(shape, list) or not all(_unsigned(d) for d in shape):
        raise SafetensorsError(f"{what}: shape {shape!r:.40} is not a list of integers >= 0")
    offsets = v["data_offsets"]
    if not isinstance(offsets, list) or len(offsets) != 2 or not all(_unsigned(o) for o in offsets):
        raise SafetensorsError(f"{what}: data_offsets {offsets!r:.40} is not [begin, end] of integers >= 0")
    begin, end = offsets
    if end < begin:
        raise SafetensorsError(f"{what}: data_offsets [{begin}, {end}] end before they begin")
    if end > data_size:
        raise SafetensorsError(f"{what}: data_offsets [{begin}, {end}] run past the {data_size}-byte data section")
    count = 1
    for d in shape:  # left to right, as the reference reader: both reject the same shapes
        count *= d
        if count > _U64_MAX:
            raise SafetensorsError(f"{what}: shape {shape} overflows 64 bits")
    size = _DTYPES[dtype][0].itemsize
    if count * size != end - begin:
        raise SafetensorsError(f"{what}: shape {shape} of {dtype} needs {count * size} bytes, "
                               f"data_offsets [{begin}, {end}] hold {end - begin}")
    return dtype, tuple(shape), begin, end


def loads(data, name="<bytes>"):
    """Parses a whole file's bytes: returns ({name: array}, {key: value}). The arrays share
    `data`'s memory (pass a bytearray for writable ones); raises SafetensorsError("name: ...")."""
    try:
        return _loads(memoryview(data).cast("B"))
    except SafetensorsError as e:
        raise SafetensorsError(f"{name}: {e}") from None


def _loads(buf):
    if len(buf) < 8:
        raise SafetensorsError(f"file is {len(buf)} bytes, too short for the 8-byte header length")
    n = int.from_bytes(buf[:8], "little")
    if n > MAX_HEADER_BYTES:
        raise SafetensorsError(f"header length {n} exceeds the limit of {MAX_HEADER_BYTES} bytes "
                               "(not a safetensors file?)")
    if n > len(buf) - 8:
        raise SafetensorsError(f"header length {n} runs past the end of the {len(buf)}-byte file (truncated?)")
    if n == 0 or buf[8] != ord("{"):
        raise SafetensorsError("header does not start with '{' (not a safetensors file?)")
    header = bytes(buf[8:8 + n])
    if b"\0" in header:  # valid JSON never holds a raw NUL; ours refuses it explicitly
        raise SafetensorsError(f"header is not valid JSON: NUL byte at header offset {header.index(0)}")
    try:
        text = header.decode("utf-8")
    except UnicodeDecodeError as e:
        raise SafetensorsError(f"header is not valid JSON: invalid UTF-8 at header offset {e.start}") from None
    root = _parse_header(text)
    data = buf[8 + n:]

    metadata, entries = {}, []
    for key, value in root.items():
        if key == "__metadata__":
            if not isinstance(value, dict):
                raise SafetensorsError(f"__metadata__ is {type(value).__name__}, expected an object")
            for mkey, mvalue in value.items():
                if not isinstance(mvalue, str):
                    raise SafetensorsError(f"metadata {_quote(mkey)} is {type(mvalue).__name__}, expected a string")
                metadata[mkey] = mvalue
            continue
        if not key:
            raise SafetensorsError("a tensor has an empty name")
        entries.append((key,) + _entry(key, value, len(data)))

    # The data section must be tiled exactly: in offset order, each tensor starts where the
    # previous one ended, and the last one ends at the end of the file.
    covered, previous = 0, None
    for key, _, _, begin, end in sorted(entries, key=lambda e: (e[3], e[4])):
        if begin < covered:
            raise SafetensorsError(f"tensor {_quote(key)} at bytes {begin}..{end} overlaps tensor "
                                   f"{_quote(previous[0])} at {previous[1]}..{previous[2]}")
        if begin > covered:
            raise SafetensorsError(f"data bytes {covered}..{begin} belong to no tensor (gap before {_quote(key)})")
        covered, previous = end, (key, begin, end)
    if covered != len(data):
        raise SafetensorsError(f"the last {len(data) - covered} of the {len(data)} data bytes belong to no tensor")

    tensors = {}
    for key, dtype, shape, begin, end in entries:
        np_dtype = _DTYPES[dtype][0]
        a = np.frombuffer(data, dtype=np_dtype, count=(end - begin) // np_dtype.itemsize, offset=begin)
        if dtype == "BF16":  # the upper half of a float32, so widening is exact
            a = (a.astype("<u4") << 16).view("<f4")
        tensors[key] = a.reshape(shape)
    return tensors, metadata


def _utf8(s, what):
    if not isinstance(s, str):
        raise SafetensorsError(f"{what} is {type(s).__name__}, expected a string")
    try:
        return s.encode("utf-8")
    except UnicodeEncodeError:
        raise SafetensorsError(f"{what} is not valid UTF-8") from None


def _layout(tensors, metadata):
    """The header bytes (length prefix and padding included) and the arrays in data order."""
    items = []
    for key, value in tensors.items():
        what = f"tensor {_quote(key) if isinstance(key, str) else repr(key)}"
        if key == "":
            raise SafetensorsError("a tensor has an empty name")
        if key == "__metadata__":
            raise SafetensorsError(f"{what}: the name is reserved for the metadata")
        raw = _utf8(key, f"{what}: the name")
        a = np.asarray(value)
        d = a.dtype.newbyteorder("<") if a.dtype.itemsize > 1 else a.dtype
        dtype = _BY_NUMPY.get(d)
        if dtype is None:
            raise SafetensorsError(f"{what}: NumPy dtype {a.dtype} has no safetensors dtype here "
                                   f"(writable: {' '.join(n for n in DTYPES if n != 'BF16')})")
        items.append((-_DTYPES[dtype][1], raw, key, dtype, np.asarray(a, dtype=d, order="C")))
    meta = {}
    for key, value in (metadata or {}).items():
        _utf8(key, f"metadata {key!r}")
        _utf8(value, f"metadata {key!r}")
        meta[key] = value
    # The reference writer's order: descending alignment, then name, bytewise (what ours
    # does with std::map order and a stable sort); metadata keys sorted, as in a std::map.
    items.sort(key=lambda item: (item[0], item[1]))
    header = {}
    if meta:
        header["__metadata__"] = {k: meta[k] for k in sorted(meta, key=lambda k: k.encode("utf-8"))}
    offset, arrays = 0, []
    for _, _, key, dtype, a in items:
        header[key] = {"dtype": dtype, "shape": list(a.shape), "data_offsets": [offset, offset + a.nbytes]}
        offset += a.nbytes
        arrays.append(a)
    text = json.dumps(header, separators=(",", ":"), ensure_ascii=False).encode("utf-8")
    text += b" " * (-len(text) % 8)
    if len(text) > MAX_HEADER_BYTES:
        raise SafetensorsError(f"header of {len(text)} bytes exceeds the {MAX_HEADER_BYTES}-byte limit of readers")
    return len(text).to_bytes(8, "little") + text, arrays


def dumps(tensors, metadata=None):
    """The bytes of a file holding `tensors` ({name: array-like}) and `metadata` ({str: str})."""
    prefix, arrays = _layout(tensors, metadata)
    return b"".join([prefix] + [a.tobytes() for a in arrays])


def read(path):
    """Reads and checks the file at `path`: ({name: writable array}, {key: value})."""
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        buf = bytearray(size)
        if f.readinto(buf) != size:
            raise SafetensorsError(f"{path}: file shrank while being read")
    return loads(buf, str(path))


def write(path, tensors, metadata=None):
    """Writes `tensors` and `metadata` to `path` as trainer/checkpoint/file.cpp does: into
    PATH.tmp, fsynced, renamed onto PATH, the directory fsynced; a failure leaves PATH as it was."""
    try:
        prefix, arrays = _layout(tensors, metadata)
    except SafetensorsError as e:
        raise SafetensorsError(f"{path}: {e}") from None
    path = os.fspath(path)
    tmp = path + ".tmp"
    try:
        os.unlink(tmp)  # a stale one from a crash; never written through (it may be a link)
    except FileNotFoundError:
        pass
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | os.O_CLOEXEC, 0o644)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(prefix)
            for a in arrays:
                f.write(a.reshape(-1).view(np.uint8))
            f.flush()
            os.fsync(f.fileno())
        os.rename(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    dfd = os.open(os.path.dirname(path) or ".", os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(dfd)
    finally:
        os.close(dfd)
