"""Choosing PyOpenGL's platform before its first import (it cannot change afterwards)."""

from __future__ import annotations

import os
import sys


class PlatformError(RuntimeError):
    """OpenGL was already imported for another platform in this process."""


def use_egl() -> None:
    """Make PyOpenGL use EGL (headless, no display); call before any ``import OpenGL``."""
    if "OpenGL.platform" in sys.modules:  # ``import OpenGL`` alone does not fix it
        current = os.environ.get("PYOPENGL_PLATFORM", "")
        if current != "egl":
            raise PlatformError(
                "OpenGL was already imported for platform "
                f"{current or 'default'!r}; headless EGL rendering needs a fresh process"
            )
        return
    os.environ["PYOPENGL_PLATFORM"] = "egl"
