"""Vertex arrays for batches: one VAO per batch, re-filled when its data changes.

A batch holds many objects (all fish, all rocks, all overlay lines) and is drawn with a
single ``glDrawElements``/``glDrawArrays`` call. Buffers grow geometrically and are
updated with ``glBufferSubData``, so per-frame uploads do not reallocate. The vertex
layout is set once, when the VAO is made: a buffer keeps its name when it grows, so an
upload is one bind and one copy (GL buffers are untyped: every upload goes through the
``GL_ARRAY_BUFFER`` target, no VAO bound), and a draw binds its VAO and draws.
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import GL as gl


class _Vbo:
    def __init__(self) -> None:
        self.id = int(gl.glGenBuffers(1))
        self.capacity = 0

    def upload(self, data: np.ndarray) -> None:
        data = np.ascontiguousarray(data)
        if not data.nbytes and self.capacity:
            return  # nothing to copy (the draw count says how much is drawn)
        gl.glBindBuffer(gl.GL_ARRAY_BUFFER, self.id)
        if data.nbytes > self.capacity:
            self.capacity = max(data.nbytes, int(self.capacity * 1.5), 256)
            gl.glBufferData(gl.GL_ARRAY_BUFFER, self.capacity, None, gl.GL_DYNAMIC_DRAW)
        if data.nbytes:
            gl.glBufferSubData(gl.GL_ARRAY_BUFFER, 0, data.nbytes, data)

    def delete(self) -> None:
        gl.glDeleteBuffers(1, [self.id])


class MeshBuffer:
    """Positions, normals and colours (float32 × 3) plus uint32 indices in one VAO;
    ``extra`` more float32 × 3 attributes at locations 3… (the plants' sway)."""

    def __init__(self, extra: int = 0) -> None:
        self.vao = int(gl.glGenVertexArrays(1))
        self.attributes = [_Vbo() for _ in range(3 + extra)]
        self.elements = _Vbo()
        self.count = 0
        gl.glBindVertexArray(self.vao)
        for location, vbo in enumerate(self.attributes):
            vbo.upload(np.zeros((1, 3), np.float32))
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(location, 3, gl.GL_FLOAT, gl.GL_FALSE, 0, ctypes.c_void_p(0))
        self.elements.upload(np.zeros(1, np.uint32))
        gl.glBindBuffer(gl.GL_ELEMENT_ARRAY_BUFFER, self.elements.id)  # VAO state
        gl.glBindVertexArray(0)

    def upload(
        self,
        positions: np.ndarray | None = None,
        normals: np.ndarray | None = None,
        colours: np.ndarray | None = None,
        indices: np.ndarray | None = None,
        extra: tuple[np.ndarray, ...] = (),
    ) -> None:
        """Replace whichever arrays are given (the others stay as they were)."""
        arrays = (positions, normals, colours, *extra)
        for vbo, data in zip(self.attributes, arrays, strict=False):
            if data is not None:
                vbo.upload(np.asarray(data, np.float32))
        if indices is not None:
            self.elements.upload(np.asarray(indices, np.uint32))
            self.count = int(len(indices))

    def draw(self) -> None:
        """Draw the batch (leaves its VAO bound: the renderer unbinds once per frame)."""
        if self.count == 0:
            return
        gl.glBindVertexArray(self.vao)
        gl.glDrawElements(gl.GL_TRIANGLES, self.count, gl.GL_UNSIGNED_INT, ctypes.c_void_p(0))

    def delete(self) -> None:
        for vbo in (*self.attributes, self.elements):
            vbo.delete()
        gl.glDeleteVertexArrays(1, [self.vao])


class LineBuffer:
    """Line segments: positions (N, 2, 3) and RGBA colours (N, 4), one draw."""

    def __init__(self) -> None:
        self.vao = int(gl.glGenVertexArrays(1))
        self.positions, self.colours = _Vbo(), _Vbo()
        self.count = 0
        gl.glBindVertexArray(self.vao)
        for location, vbo, size in ((0, self.positions, 3), (2, self.colours, 4)):
            vbo.upload(np.zeros((1, size), np.float32))
            gl.glEnableVertexAttribArray(location)
            gl.glVertexAttribPointer(
                location, size, gl.GL_FLOAT, gl.GL_FALSE, 0, ctypes.c_void_p(0)
            )
        gl.glBindVertexArray(0)

    def upload(self, segments: np.ndarray, colours: np.ndarray) -> None:
        segments = np.asarray(segments, np.float32).reshape(-1, 3)
        rgba = np.asarray(colours, np.float32)
        if rgba.shape[-1] == 3:
            rgba = np.concatenate([rgba, np.ones((len(rgba), 1), np.float32)], axis=1)
        rgba = np.repeat(rgba, 2, axis=0)
        self.positions.upload(segments)
        self.colours.upload(rgba)
        self.count = len(segments)

    def draw(self) -> None:
        """Draw the segments (leaves the VAO bound, as :meth:`MeshBuffer.draw`)."""
        if self.count == 0:
            return
        gl.glBindVertexArray(self.vao)
        gl.glDrawArrays(gl.GL_LINES, 0, self.count)

    def delete(self) -> None:
        self.positions.delete()
        self.colours.delete()
        gl.glDeleteVertexArrays(1, [self.vao])
