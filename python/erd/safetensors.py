"""The safetensors format (huggingface/safetensors; docs/spec/formats.md 1) read with numpy
alone, for machines without the safetensors package (Debian 12 has none): an 8-byte
little-endian header length N, N bytes of JSON giving each tensor's dtype, shape and byte range,
then the little-endian, row-major data.

    tensors, metadata = erd.safetensors.load("models/mlp.safetensors")
    tensors["norm.mean"].shape          # (99,)
    metadata["erd.model"]               # 'mlp'
    model.load_state_dict({k: torch.from_numpy(v.astype("float32")) for k, v in tensors.items()})

Arrays view the bytes read (read-only); F16 stays float16, as the file stores it.
"""
import json
import struct

import numpy as np

_DTYPES = {
    "F64": "<f8", "F32": "<f4", "F16": "<f2", "I64": "<i8", "I32": "<i4", "I16": "<i2",
    "I8": "i1", "U8": "u1", "BOOL": "?",
}
# The reference's MAX_HEADER_SIZE: longer headers are refused, as the reference refuses them.
_MAX_HEADER = 100_000_000


def load(path):
    """(tensors, metadata): {name: numpy array} in header order and the __metadata__ strings.
    Raises ValueError naming the file for what the reference would refuse to read."""
    with open(path, "rb") as f:
        data = f.read()
    if len(data) < 8:
        raise ValueError(f"{path}: {len(data)} bytes, too short for the 8-byte header length")
    (n,) = struct.unpack("<Q", data[:8])
    if n > _MAX_HEADER or 8 + n > len(data):
        raise ValueError(f"{path}: header length {n} does not fit the file's {len(data)} bytes")
    header = json.loads(data[8:8 + n])
    metadata = header.pop("__metadata__", {}) or {}
    body = memoryview(data)[8 + n:]
    tensors = {}
    for name, entry in header.items():
        dtype = _DTYPES.get(entry["dtype"])
        if dtype is None:
            raise ValueError(f"{path}: tensor {name} has dtype {entry['dtype']}, expected one of "
                             f"{', '.join(_DTYPES)}")
        begin, end = entry["data_offsets"]
        shape = tuple(entry["shape"])
        count = int(np.prod(shape, dtype=np.int64))
        if not 0 <= begin <= end <= len(body) or end - begin != count * np.dtype(dtype).itemsize:
            raise ValueError(f"{path}: tensor {name} of shape {list(shape)} and dtype "
                             f"{entry['dtype']} has bytes [{begin}, {end}) of {len(body)}")
        tensors[name] = np.frombuffer(body[begin:end], dtype=dtype).reshape(shape)
    return tensors, metadata
