"""Plain-OpenGL drawing of the aquarium, written against whatever GL context is current.

The same code runs inside the studio's QOpenGLWidget (GLX under X/Xvfb) and on a
headless EGL pbuffer-less context (:mod:`btstudio.ui.gl.egl_context`) for ``btstudio
shot`` and the tests. PyOpenGL picks its platform at first import, so headless callers
must call :func:`btstudio.ui.gl.platform.use_egl` before anything imports ``OpenGL``.
"""
