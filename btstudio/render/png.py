"""Writing RGB images as PNG with zlib only (no Qt, no Pillow), atomically."""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

from btstudio.yamlio import atomic_write_bytes


def encode_png(rgb: np.ndarray) -> bytes:
    """PNG bytes of an (H, W, 3) uint8 image (8-bit RGB, no interlace)."""
    image = np.ascontiguousarray(rgb, np.uint8)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"expected an (H, W, 3) image, got shape {image.shape}")
    height, width, _ = image.shape
    raw = np.hstack([np.zeros((height, 1), np.uint8), image.reshape(height, width * 3)]).tobytes()

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )


def decode_png(data: bytes) -> np.ndarray:
    """Decode an 8-bit RGB, filter-0 PNG as written by :func:`encode_png` (for tests/tools)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG file")
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        if kind == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(height, 1 + width * 3)
    if np.any(raw[:, 0] != 0):
        raise ValueError("only unfiltered PNG rows are supported")
    return raw[:, 1:].reshape(height, width, 3).copy()


def write_png(path: str | Path, rgb: np.ndarray) -> None:
    """Write the image to ``path`` atomically."""
    atomic_write_bytes(Path(path), encode_png(rgb))
