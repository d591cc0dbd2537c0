"""Everything that talks to OpenGL, and the only package that imports `pyglet.gl`.

Importing this package imports nothing: `headless.select_headless()` must run before the
first import of `pyglet.gl`, so its modules are imported one by one, when used.
"""
