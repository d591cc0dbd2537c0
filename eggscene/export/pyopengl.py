"""`eggscene export SCENE -o lab.py`: the scene as the exercise's program in Python with
PyOpenGL and GLUT, from `gl1.describe`'s description: the C program's structure (`c`),
function by function, in Python.

    python lab.py [--snapshot OUT.ppm] [--time T]
"""

from __future__ import annotations

import textwrap

import numpy as np

from eggscene.export import gl1
from eggscene.export.shapes import ArrayShape, GlutTeapot, GridShape, Syntax
from eggscene.export.shapes import number as _num

SYNTAX = Syntax(
    functions={"abs": "fabs"},
    power="pow({0}, {1})",
    select="({2} if ({0}) <= ({1}) else {3})",
    sign="((({0}) > 0.0) - (({0}) < 0.0))",
    pi="pi",
)
BUTTONS = {"left": "GLUT_LEFT_BUTTON", "middle": "GLUT_MIDDLE_BUTTON",
           "right": "GLUT_RIGHT_BUTTON"}  # fmt: skip
LINE_LENGTH = 100


def _arg(arg: gl1.Arg) -> str:
    if isinstance(arg, gl1.Enum):
        return arg.name
    if isinstance(arg, gl1.Code):
        return arg.text
    if isinstance(arg, gl1.Vec):
        return "(" + ", ".join(_arg(v) for v in arg.values) + ")"
    if isinstance(arg, bool | int):
        return str(int(arg))
    return _num(arg)


def _comment(text: str, indent: str) -> list[str]:
    out = []
    for line in text.splitlines() or [""]:
        out += textwrap.wrap(line, LINE_LENGTH - len(indent) - 2, subsequent_indent=(
            " " * (len(line) - len(line.lstrip())))) or [""]  # fmt: skip
    return [f"{indent}# {line}".rstrip() for line in out]


def _commented(line: str, why: str, indent: str) -> list[str]:
    if not why:
        return [line]
    if len(line) + len(why) + 4 <= LINE_LENGTH:
        return [f"{line}  # {why}"]
    return [*_comment(why, indent), line]


def _why(s: gl1.Call | gl1.Local) -> str:
    return ": ".join(p for p in (s.key, getattr(s, "why", None)) if p)


def statements(body: tuple[gl1.Statement, ...], program: gl1.Program, indent: str = "    "
               ) -> list[str]:  # fmt: skip
    """The Python lines of `body`."""
    out = []
    for s in body:
        if isinstance(s, gl1.Comment):
            out += _comment(s.text, indent)
        elif isinstance(s, gl1.Call):
            out += _commented(f"{indent}{s.function}({', '.join(_arg(a) for a in s.args)})",
                              _why(s), indent)  # fmt: skip
        elif isinstance(s, gl1.Local):
            values = ", ".join(_arg(v) for v in s.values)
            out += _commented(f"{indent}{s.name} = ({values})", _why(s), indent)
        elif isinstance(s, gl1.Draw):
            shape = program.shapes[s.shape]
            if isinstance(shape.code, GlutTeapot):
                line = f"{indent}glutSolidTeapot({_num(shape.code.size)})"
            else:
                line = f"{indent}glCallList({shape.name}_list)"
            out += _commented(line, f"{shape.key}: {shape.description}", indent)
    return out or [f"{indent}pass"]


# --- shapes --------------------------------------------------------------------------------


def _parameter(low: float, high: float, index: str, steps: str) -> str:
    """The grid's parameter at `index` of `steps`, its last sample exactly `high`."""
    if (low, high) == (0.0, 1.0):
        return f"{index} / {steps}"
    return (f"{_num(high)} if {index} == {steps} else {_num(low)} + ({_num(high)} - "
            f"{_num(low)}) * ({index} / {steps})")  # fmt: skip


def _reversed_test(code: GridShape) -> str:
    tests = []
    for i0, i1, j0, j1 in code.reversed_cells:
        parts = [f"{lo} <= {var} < {hi}" for var, lo, hi, n in (("i", i0, i1, code.nu),
                                                                 ("j", j0, j1, code.nv))
                 if lo > 0 or hi < n]  # fmt: skip
        tests.append("(" + " and ".join(parts) + ")" if parts else "True")
    return " or ".join(tests) or "False"


def _grid(name: str, code: GridShape) -> list[str]:
    n = name.upper()
    (u0, u1), (v0, v1) = code.u_range, code.v_range
    x, y, z = (f.code(SYNTAX) for f in code.position)
    lines = [
        f"{n}_NU, {n}_NV = {code.nu}, {code.nv}",
        "",
        "",
        f"def {name}_reversed(i, j):",
        '    """Whether cell (i, j) is wound the other way round (r_u x r_v points inward)."""',
        f"    return {_reversed_test(code)}",
        "",
        "",
        f"def {name}_build():",
        '    """The points (object space) and unit normals of the grid, [i][j]."""',
        f"    point = [[None] * ({n}_NV + 1) for _ in range({n}_NU + 1)]",
        f"    normal = [[(0.0, 0.0, 1.0)] * ({n}_NV + 1) for _ in range({n}_NU + 1)]",
        f"    for i in range({n}_NU + 1):",
        f"        u = {_parameter(u0, u1, 'i', f'{n}_NU')}",
        f"        for j in range({n}_NV + 1):",
        f"            v = {_parameter(v0, v1, 'j', f'{n}_NV')}",
        f"            point[i][j] = ({x},",
        f"                           {y},",
        f"                           {z})",
    ]  # fmt: skip
    if code.normal == "derived":
        xu, yu, zu, xv, yv, zv = (f.code(SYNTAX) for f in code.normal_formulas)
        lines += [
            "            try:  # the partial derivatives, and N = r_u x r_v as the exercise has it",
            f"                xu = {xu}",
            f"                yu = {yu}",
            f"                zu = {zu}",
            f"                xv = {xv}",
            f"                yv = {yv}",
            f"                zv = {zv}",
            f"                sign = -1.0 if {name}_reversed(min(i, {n}_NU - 1), "
            f"min(j, {n}_NV - 1)) else 1.0",
            "                n = (sign * (yu * zv - zu * yv), sign * (zu * xv - xu * zv),",
            "                     sign * (xu * yv - yu * xv))",
            "            except (ArithmeticError, ValueError):  # C's double gives inf or nan here",
            "                n = (nan, nan, nan)",
            "            normal[i][j] = unit(n)",
        ]  # fmt: skip
    elif code.normal == "formula":
        nx, ny, nz = (f.code(SYNTAX) for f in code.normal_formulas)
        lines += [
            "            try:",
            f"                n = ({nx},",
            f"                     {ny},",
            f"                     {nz})",
            "            except (ArithmeticError, ValueError):  # C's double gives inf or nan here",
            "                n = (nan, nan, nan)",
            "            normal[i][j] = unit(n)",
        ]
    fix = code.fix
    for i, normal in fix.rows:
        lines.append(f"    for j in range({n}_NV + 1):  # the pole u = row {i}")
        lines.append(f"        normal[{i}][j] = ({', '.join(_num(c) for c in normal)})")
    for j, normal in fix.columns:
        lines.append(f"    for i in range({n}_NU + 1):  # the pole v = column {j}")
        lines.append(f"        normal[i][{j}] = ({', '.join(_num(c) for c in normal)})")
    for i, j, normal in fix.points:
        lines.append(f"    normal[{i}][{j}] = ({', '.join(_num(c) for c in normal)})"
                     "  # a singular point")
    lines += ["    return point, normal", "", ""]
    lines += [
        f"def {name}_draw():",
        "    point, normal = " + f"{name}_build()",
    ]
    if code.normal == "none":
        lines.append("    glNormal3f(0.0, 0.0, 1.0)  # normals: none, GL's default normal")
    lines += [
        "",
        "    def triangle(*corners):  # counter-clockwise from outside",
    ]
    if code.normal == "faceted":
        lines.append("        face_normal(*(point[a][b] for a, b in corners))")
    lines.append("        for a, b in corners:")
    if code.normal in ("formula", "derived"):
        lines.append("            glNormal3dv(normal[a][b])")
    lines += [
        "            glVertex3dv(point[a][b])",
        "",
        "    glBegin(GL_TRIANGLES)",
        f"    for i in range({n}_NU):",
        f"        for j in range({n}_NV):",
        f"            if not {name}_reversed(i, j):",
        "                triangle((i, j), (i + 1, j), (i + 1, j + 1))",
        "                triangle((i, j), (i + 1, j + 1), (i, j + 1))",
        "            else:",
        "                triangle((i, j), (i + 1, j + 1), (i + 1, j))",
        "                triangle((i, j), (i, j + 1), (i + 1, j + 1))",
        "    glEnd()",
    ]
    return lines


def _rows(values: np.ndarray, fmt: str) -> list[str]:
    return ["    (" + ", ".join(fmt % c for c in row) + ")," for row in values]


def _arrays(name: str, code: ArrayShape) -> list[str]:
    n = name.upper()
    return [
        f"{n}_POSITIONS = (  # object space",
        *_rows(code.positions, "%.9g"),
        ")",
        f"{n}_NORMALS = (",
        *_rows(code.normals, "%.9g"),
        ")",
        f"{n}_TRIANGLES = (  # counter-clockwise from outside",
        *_rows(code.triangles, "%d"),
        ")",
        "",
        "",
        f"def {name}_draw():",
        "    glBegin(GL_TRIANGLES)",
        f"    for triangle in {n}_TRIANGLES:",
        "        for a in triangle:",
        f"            glNormal3fv({n}_NORMALS[a])",
        f"            glVertex3fv({n}_POSITIONS[a])",
        "    glEnd()",
    ]


def _shape(shape: gl1.ShapeDef) -> list[str]:
    code = shape.code
    if isinstance(code, GlutTeapot):
        return []
    head = _comment(f"{shape.key}: {shape.description}\n{code.comment}", "")
    body = _grid(shape.name, code) if isinstance(code, GridShape) else _arrays(shape.name, code)
    return [*head, *body, "", ""]


# --- the program ----------------------------------------------------------------------------


def _header(program: gl1.Program, output: str) -> list[str]:
    name = output.rsplit("/", 1)[-1]
    lines = [
        f"{program.title}",
        "",
        f"Written by `eggscene export {program.source} -o {name}`: the scene as the exercise's "
        "program, OpenGL 1.x lighting with GLUT, in Python with PyOpenGL. Run:",
        "",
        f"    python {name}                      drag with the bound mouse buttons; Esc quits",
        f"    python {name} --snapshot OUT.ppm   one frame at the window size, a binary PPM",
        f"    python {name} --time T             hold the animation at T seconds",
    ]  # fmt: skip
    if program.notes:
        lines += ["", "What OpenGL 1.x cannot do here, and what this program draws instead:"]
        lines += [f"  {note.key}: {note.message}." for note in program.notes]
        sets = " ".join(f"--set {s}" for s in program.settings)
        lines += ["eggscene draws what this program draws with:",
                  f"    eggscene render {program.source} {sets} -o same.png"]  # fmt: skip
    wrapped = [w for line in lines for w in ([line] if line.startswith("    ") else textwrap.wrap(
        line, LINE_LENGTH, subsequent_indent=" " * (len(line) - len(line.lstrip()))) or [""])]
    safe = [line.replace("\\", "\\\\").replace('"""', '\\"""') for line in wrapped]
    return ['"""' + safe[0], *safe[1:], '"""']


HELPERS = '''

def unit(n):
    """n / |n|; a zero (or not finite) normal stays as it is."""
    length = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
    return tuple(c / length for c in n) if length > 0.0 else tuple(n)


def face_normal(a, b, c):
    """The triangle's own normal, (b - a) x (c - a): normals: faceted."""
    e = (b[0] - a[0], b[1] - a[1], b[2] - a[2])
    f = (c[0] - a[0], c[1] - a[1], c[2] - a[2])
    glNormal3dv(unit((e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2],
                      e[0] * f[1] - e[1] * f[0])))
'''


def write(program: gl1.Program, output: str = "lab.py") -> str:
    """The Python source of `program`."""
    w, h = program.size
    globals_ = ["drag_button", "drag_x", "drag_y", *(s.name for s in program.states)]
    lines = [*_header(program, output), ""]
    lines += [
        "import os",
        "import sys",
        "from math import (acos, asin, atan, atan2, cos, cosh, exp, fabs, log, nan, pi, pow, sin,",
        "                  sinh, sqrt, tan, tanh)",
        "",
        "import OpenGL",
        "",
        "OpenGL.ERROR_CHECKING = False  # before importing GL: glGetError after every call is slow",
        "from OpenGL.GL import *  # noqa: E402, F403",
        "from OpenGL.GLU import *  # noqa: E402, F403",
        "from OpenGL.GLUT import *  # noqa: E402, F403",
        "",
        "DEG = pi / 180.0  # radians per degree",
        f"window_width, window_height = {w}, {h}  # window.size",
        f"start_time = {_num(program.start_time)}  # seconds",
        "hold_time = False  # --time T: the animation held at T",
        "snapshot_path = None  # --snapshot OUT.ppm",
        "drag_button, drag_x, drag_y = None, 0, 0  # the button held, where it was",
        "",
    ]  # fmt: skip
    if program.states:
        lines.append("# What the mouse moves, in degrees (the exercise's azimuth and elevation)")
        lines += [f"{s.name} = {_num(s.value)}  # {s.key}" for s in program.states]
    lines += [*HELPERS.split("\n"), ""]
    for shape in program.shapes:
        lines += _shape(shape)
    for shape in program.shapes:
        if not isinstance(shape.code, GlutTeapot):
            lines.append(f"{shape.name}_list = None")
    lines += ["", "", "def MyInit():",
              '    """The light model, the lights and the shading, set once."""']  # fmt: skip
    lists = [s.name for s in program.shapes if not isinstance(s.code, GlutTeapot)]
    if lists:
        lines.append(f"    global {', '.join(f'{n}_list' for n in lists)}")
    lines += statements(program.setup, program)
    for name in lists:
        lines += [f"    {name}_list = glGenLists(1)  # drawn once into a display list",
                  f"    glNewList({name}_list, GL_COMPILE)", f"    {name}_draw()",
                  "    glEndList()"]  # fmt: skip
    lines += [
        "",
        "",
        "def now():",
        '    """The animation time, seconds."""',
        "    if hold_time:",
        "        return start_time",
        "    return start_time + glutGet(GLUT_ELAPSED_TIME) / 1000.0",
        "",
        "",
        "def write_snapshot(path):",
        '    """One frame as a binary PPM, top row first (glReadPixels starts at the bottom)."""',
        "    w, h = glutGet(GLUT_WINDOW_WIDTH), glutGet(GLUT_WINDOW_HEIGHT)",
        "    glPixelStorei(GL_PACK_ALIGNMENT, 1)",
        "    glReadBuffer(GL_BACK)",
        "    pixels = bytes(glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE))",
        "    with open(path, 'wb') as out:",
        "        out.write(b'P6\\n%d %d\\n255\\n' % (w, h))",
        "        for y in range(h - 1, -1, -1):",
        "            out.write(pixels[y * w * 3 : (y + 1) * w * 3])",
        "",
        "",
        "def RenderScene():",
        '    """The camera, the lights where they are now, and the objects."""',
        "    t = now()",
        "    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT)",
        "    glMatrixMode(GL_MODELVIEW)",
        "    glLoadIdentity()",
    ]
    lines += statements(program.camera, program)
    lines.append("    # the lights, world space: set with the camera's matrix loaded")
    lines += statements(program.lights, program)
    lines += statements(program.objects, program)
    lines += [
        "    if snapshot_path is not None:",
        "        glFinish()",
        "        write_snapshot(snapshot_path)",
        "        os._exit(0)  # glutMainLoop never returns; an exception here GLUT would swallow",
        "    glutSwapBuffers()",
        "",
        "",
        "def ChangeSize(w, h):",
        "    global window_width, window_height",
        "    aspect = w / max(h, 1)",
        "    window_width, window_height = w, h",
        "    glViewport(0, 0, w, h)",
        "    glMatrixMode(GL_PROJECTION)",
        "    glLoadIdentity()",
    ]
    lines += statements(program.projection, program)
    lines += [
        "    glMatrixMode(GL_MODELVIEW)",
        "",
        "",
        "def Mouse(button, state, x, y):",
        "    global drag_button, drag_x, drag_y",
        "    drag_button = button if state == GLUT_DOWN else None",
        "    drag_x, drag_y = x, y",
        "",
        "",
        "def Motion(x, y):",
        '    """The exercise\'s drag: horizontal motion turns the azimuth, vertical the '
        'elevation."""',
        f"    global {', '.join(globals_)}",
        "    dx, dy = x - drag_x, y - drag_y",
        "    drag_x, drag_y = x, y",
    ]
    for d in program.drags:
        lines += [
            f"    if drag_button == {BUTTONS[d.button]}:  # {d.key}",
            f"        {d.azimuth} += dx * {_num(d.degrees_per_pixel)}",
            f"        {d.elevation} -= dy * {_num(d.degrees_per_pixel)}  # up is up",
        ]
    lines += [
        "    glutPostRedisplay()",
        "",
        "",
        "def Keyboard(key, x, y):",
        "    if key == b'\\x1b':  # Esc",
        "        os._exit(0)",
        "",
        "",
        "def Timer(value):",
        '    """The animation: a frame about every 16 ms."""',
        "    glutPostRedisplay()",
        "    glutTimerFunc(16, Timer, value)",
        "",
        "",
        "def main(argv):",
        "    global start_time, hold_time, snapshot_path",
        "    args = list(argv[1:])",
        "    while args:",
        "        flag = args.pop(0)",
        "        if flag == '--snapshot' and args:",
        "            snapshot_path = args.pop(0)",
        "        elif flag == '--time' and args:",
        "            start_time, hold_time = float(args.pop(0)), True",
        "        else:",
        "            print(f'usage: {argv[0]} [--snapshot OUT.ppm] [--time T]', file=sys.stderr)",
        "            return 2",
        "    if snapshot_path is not None:",
        "        hold_time = True  # the snapshot is the frame at the start time",
        "    glutInit(argv[:1])",
        "    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH)",
        "    glutInitWindowSize(window_width, window_height)",
        f"    glutCreateWindow({program.title.encode('utf-8')!r})",
        "    MyInit()",
        "    glutDisplayFunc(RenderScene)",
        "    glutReshapeFunc(ChangeSize)",
        "    glutMouseFunc(Mouse)",
        "    glutMotionFunc(Motion)",
        "    glutKeyboardFunc(Keyboard)",
    ]
    if program.animated:
        lines += ["    if snapshot_path is None and not hold_time:",
                  "        glutTimerFunc(16, Timer, 0)"]  # fmt: skip
    lines += [
        "    glutMainLoop()",
        "    return 0",
        "",
        "",
        'if __name__ == "__main__":',
        "    sys.exit(main(sys.argv))",
        "",
    ]
    return "\n".join(lines)
