"""Plain-OpenGL drawing of the aquarium, written against whatever GL context is current.

The same code runs inside the studio's native GL window (GLX under X/Xvfb) and on a
headless EGL pbuffer-less context (:mod:`btstudio.ui.gl.egl_context`) for ``btstudio
shot`` and the tests. PyOpenGL picks its platform at first import, so headless callers
must call :func:`btstudio.ui.gl.platform.use_egl` before anything imports ``OpenGL``.
"""

import OpenGL

# Before OpenGL.GL is imported (the flags shape its wrappers): no glGetError after every
# call — it doubled the GL calls per frame, and each ctypes call gives the GIL away to the
# simulation thread and waits to get it back. Errors are read where they matter
# (renderer.clear_errors, the shader compile and link status).
OpenGL.ERROR_CHECKING = False
