"""The lighting formula's text, written once (att's right-hand side: `scene.light.attenuation`).

docs/scene-format.md is generated with it (`eggscene.config.markdown`); the CPU reference's
docstring (`eggscene.cpu.formula`), the GLSL's header (`shading/glsl/lighting.glsl`) and the
README show it too, and tests/unit/test_formula.py fails when one of them differs.
"""

from __future__ import annotations

from eggscene.scene.light import attenuation

FORMULA = f"""\
I = ke + ka*Ga + sum over enabled lights [ ka*Ia*spot*(att if attenuate_ambient else 1)
                 + att*spot * (kd*Id*max(N.L, 0) + ks*Is*max(S, 0)^n * [N.L > 0]) ]
att = {attenuation()}
d = |position - p|   (a directional light: att = 1)
L = normalize(position - p), or a directional light's -direction   (GL's w = 0)
spot = 1 (point, directional, cutoff 180); 0 where -L.D < cos(cutoff); else (-L.D)^exponent
S = R.V, R = reflect(-L, N)   (model phong)      S = N.H, H = normalize(L + V)   (blinn)
V = normalize(-p)             (viewer local)     V = (0, 0, 1)                (infinite)
"""
"""The colour of a point p, per channel, every vector unit and in eye space (the eye at the
origin, looking down -z); the sum is clamped to [0, 1]. Lines of at most 95 characters."""
