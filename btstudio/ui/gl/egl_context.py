"""A headless OpenGL 3.3 core context on Mesa's surfaceless EGL platform, with an FBO.

No X server or display is needed. Call :func:`btstudio.ui.gl.platform.use_egl` before the
first OpenGL import in the process (``btstudio shot`` does it first thing).
"""

from __future__ import annotations

import ctypes

import numpy as np
from OpenGL import EGL
from OpenGL import GL as gl

from btstudio.ui.gl.framebuffer import Framebuffer

EGL_PLATFORM_SURFACELESS_MESA = 0x31DD
EGL_CONTEXT_OPENGL_PROFILE_MASK = 0x30FD
EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT = 0x1


class EglError(RuntimeError):
    """No usable headless OpenGL (EGL) on this machine."""


class HeadlessContext:
    """A current GL context plus an offscreen framebuffer of ``width``×``height``."""

    def __init__(self, width: int, height: int, samples: int = 4) -> None:
        self.display = self._display()
        major, minor = EGL.EGLint(), EGL.EGLint()
        if not EGL.eglInitialize(self.display, ctypes.pointer(major), ctypes.pointer(minor)):
            raise EglError("eglInitialize failed")
        attribs = (EGL.EGLint * 5)(
            EGL.EGL_RENDERABLE_TYPE,
            EGL.EGL_OPENGL_BIT,
            EGL.EGL_SURFACE_TYPE,
            EGL.EGL_PBUFFER_BIT,
            EGL.EGL_NONE,
        )
        config, count = EGL.EGLConfig(), EGL.EGLint()
        if (
            not EGL.eglChooseConfig(
                self.display, attribs, ctypes.pointer(config), 1, ctypes.pointer(count)
            )
            or count.value < 1
        ):
            raise EglError("no EGL config for desktop OpenGL")
        EGL.eglBindAPI(EGL.EGL_OPENGL_API)
        ctx_attribs = (EGL.EGLint * 7)(
            EGL.EGL_CONTEXT_MAJOR_VERSION,
            3,
            EGL.EGL_CONTEXT_MINOR_VERSION,
            3,
            EGL_CONTEXT_OPENGL_PROFILE_MASK,
            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
            EGL.EGL_NONE,
        )
        self.context = EGL.eglCreateContext(self.display, config, EGL.EGL_NO_CONTEXT, ctx_attribs)
        if not self.context:
            raise EglError("could not create an OpenGL 3.3 core context")
        if not EGL.eglMakeCurrent(
            self.display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, self.context
        ):
            raise EglError("eglMakeCurrent failed (surfaceless contexts unsupported?)")
        self.framebuffer = Framebuffer(width, height, samples)

    @staticmethod
    def _display():
        try:
            from OpenGL.EGL.EXT.platform_base import eglGetPlatformDisplayEXT

            display = eglGetPlatformDisplayEXT(
                EGL_PLATFORM_SURFACELESS_MESA, EGL.EGL_DEFAULT_DISPLAY, None
            )
        except Exception as exc:
            raise EglError(f"no surfaceless EGL display: {exc}") from exc
        if not display:
            raise EglError("no surfaceless EGL display")
        return display

    @property
    def width(self) -> int:
        return self.framebuffer.width

    @property
    def height(self) -> int:
        return self.framebuffer.height

    def resize(self, width: int, height: int) -> None:
        self.framebuffer.delete()
        self.framebuffer = Framebuffer(width, height, self.framebuffer.samples)

    def read_rgb(self) -> np.ndarray:
        """The rendered image as (height, width, 3) uint8, top row first."""
        return self.framebuffer.read_rgb()

    def close(self) -> None:
        self.framebuffer.delete()
        gl.glFinish()
        EGL.eglMakeCurrent(self.display, EGL.EGL_NO_SURFACE, EGL.EGL_NO_SURFACE, EGL.EGL_NO_CONTEXT)
        EGL.eglDestroyContext(self.display, self.context)
        EGL.eglTerminate(self.display)
