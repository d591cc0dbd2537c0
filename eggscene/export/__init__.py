"""The scene as the exercise's own program: `eggscene export SCENE -o lab.c | lab.py`.

- `gl1`: the one description of the scene's OpenGL 1.x calls (lights, light model,
  materials, the scene graph's transforms, what GL 1.x cannot do), shared by both languages;
- `shapes`: the adapter to shape kinds and formula trees (the only module that knows them);
- `c`, `pyopengl`: the two writers, each formatting that description in its language;
- `command`: the `.c` / `.py` branch of `eggscene export`;
- `agreement`: build, run (`--snapshot`) and compare a program with `eggscene render`.
"""
