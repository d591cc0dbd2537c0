"""Are a scene's normals right? Each object's drawn normals against exact references.

`check` (one `Check` per object, `check_scene`), the exact references (`exact`: mpmath at 50
digits; `extended`: the same in long double, vectorised), the angles and failures they are
measured by (`angles`), normals from positions alone (`estimators`), and the heat map
(`plot`, matplotlib). numpy and mpmath, no GL: `eggscene normals` and the deeper studies of
`python -m tools.normals` share them.
"""
