"""The window and what drives it: input bindings, orbit controllers, the HUD's layout and
live reload. Only `window` imports pyglet; the rest is plain Python and numpy."""
