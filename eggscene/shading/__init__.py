"""The lit program as text, no GL: its key and defines (`program`), GLSL assembly from the
chunks in `glsl/` (`assemble`), what the compiler sees and says (`diagnostics`), and the
float32 values it is given (`uploads`)."""
