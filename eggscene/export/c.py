"""`eggscene export SCENE -o lab.c`: the scene as the exercise's C program (C99, OpenGL 1.x,
GLU, GLUT as freeglut provides it), from `gl1.describe`'s description.

    cc lab.c -o lab -lglut -lGLU -lGL -lm
    ./lab [--snapshot OUT.ppm] [--time T]

The program follows the exercise: `MyInit` sets the light model, the lights and the shading
once; `RenderScene` places the camera, the lights (world space, as the exercise sets
GL_POSITION after gluLookAt) and draws the scene graph with glMaterialfv before each object;
the egg and parametric shapes are computed in loops over (u, v) with their normals, and drawn
as glBegin(GL_TRIANGLES) with glNormal3fv / glVertex3fv into a display list.
"""

from __future__ import annotations

import textwrap

import numpy as np

from eggscene.export import gl1
from eggscene.export.shapes import ArrayShape, GlutTeapot, GridShape, Syntax
from eggscene.export.shapes import number as _num

SYNTAX = Syntax(
    functions={"abs": "fabs", "min": "fmin", "max": "fmax"},
    power="pow({0}, {1})",
    select="(({0}) <= ({1}) ? ({2}) : ({3}))",
    sign="((({0}) > 0.0) - (({0}) < 0.0))",
    pi="PI",
)
LINE_LENGTH = 100
BUTTONS = {"left": "GLUT_LEFT_BUTTON", "middle": "GLUT_MIDDLE_BUTTON",
           "right": "GLUT_RIGHT_BUTTON"}  # fmt: skip


def _arg(arg: gl1.Arg) -> str:
    if isinstance(arg, gl1.Enum):
        return arg.name
    if isinstance(arg, gl1.Code):
        return arg.text
    if isinstance(arg, gl1.Vec):
        return "(const GLfloat[]){" + ", ".join(_arg(v) for v in arg.values) + "}"
    if isinstance(arg, bool | int):
        return str(int(arg))
    return _num(arg)


def _comment(text: str, indent: str) -> list[str]:
    lines = []
    for line in text.replace("*/", "* /").splitlines() or [""]:  # a name must not end it
        if line.startswith("    "):  # a command: kept on its line, to be copied
            lines.append(line)
            continue
        lines += textwrap.wrap(line, LINE_LENGTH - len(indent) - 3, subsequent_indent=(
            " " * (len(line) - len(line.lstrip())))) or [""]  # fmt: skip
    if len(lines) == 1:
        return [f"{indent}/* {lines[0]} */"]
    return [f"{indent}/* {lines[0]}"] + [f"{indent} * {line}".rstrip() for line in lines[1:]] + [
        f"{indent} */"]  # fmt: skip


def _why(call: gl1.Call | gl1.Local) -> str:
    parts = [p for p in (call.key, getattr(call, "why", None)) if p]
    return ": ".join(parts)


def _commented(line: str, why: str, indent: str) -> list[str]:
    """`line` with `why` after it, or above it where the two would pass the line length."""
    if not why:
        return [line]
    if len(line) + len(why) + 6 <= LINE_LENGTH:
        return [f"{line}  /* {why.replace('*/', '* /')} */"]
    return [*_comment(why, indent), line]


def statements(body: tuple[gl1.Statement, ...], program: gl1.Program, indent: str = "    "
               ) -> list[str]:  # fmt: skip
    """The C lines of `body`."""
    out = []
    for s in body:
        if isinstance(s, gl1.Comment):
            out += _comment(s.text, indent)
        elif isinstance(s, gl1.Call):
            out += _commented(f"{indent}{s.function}({', '.join(_arg(a) for a in s.args)});",
                              _why(s), indent)  # fmt: skip
        elif isinstance(s, gl1.Local):
            values = ", ".join(_arg(v) for v in s.values)
            out += _commented(f"{indent}GLfloat {s.name}[4] = {{{values}}};", _why(s), indent)
        elif isinstance(s, gl1.Draw):
            shape = program.shapes[s.shape]
            if isinstance(shape.code, GlutTeapot):
                out.append(f"{indent}glutSolidTeapot({_num(shape.code.size)});  /* "
                           f"{shape.key}: {shape.description} */")
            else:
                out.append(f"{indent}glCallList({shape.name}_list);  /* {shape.key}: "
                           f"{shape.description} */")
    return out


# --- shapes --------------------------------------------------------------------------------


def _grid(name: str, code: GridShape) -> list[str]:
    n = name.upper()
    (u0, u1), (v0, v1) = code.u_range, code.v_range
    x, y, z = (f.code(SYNTAX) for f in code.position)
    lines = [
        f"#define {n}_NU {code.nu}",
        f"#define {n}_NV {code.nv}",
        f"static GLfloat {name}_point[{n}_NU + 1][{n}_NV + 1][3];  /* object space */",
    ]
    if code.normal in ("formula", "derived"):
        lines.append(f"static GLfloat {name}_normal[{n}_NU + 1][{n}_NV + 1][3];  /* unit */")
    lines += [
        f"static GLuint {name}_list;",
        "",
        "/* Whether cell (i, j) is wound the other way round (r_u x r_v points inward there). */",
        f"static int {name}_reversed(int i, int j)",
        "{",
        *_reversed_body(code),
        "}",
        "",
        f"static void {name}_build(void)",
        "{",
        f"    for (int i = 0; i <= {n}_NU; i++) {{",
        f"        for (int j = 0; j <= {n}_NV; j++) {{",
        f"            double u = {_parameter(u0, u1, 'i', f'{n}_NU')};",
        f"            double v = {_parameter(v0, v1, 'j', f'{n}_NV')};",
        f"            {name}_point[i][j][0] = (GLfloat)({x});",
        f"            {name}_point[i][j][1] = (GLfloat)({y});",
        f"            {name}_point[i][j][2] = (GLfloat)({z});",
    ]  # fmt: skip
    if code.normal == "derived":
        xu, yu, zu, xv, yv, zv = (f.code(SYNTAX) for f in code.normal_formulas)
        lines += [
            "            /* the partial derivatives; N = r_u x r_v as the exercise computes it */",
            f"            double xu = {xu};",
            f"            double yu = {yu};",
            f"            double zu = {zu};",
            f"            double xv = {xv};",
            f"            double yv = {yv};",
            f"            double zv = {zv};",
            f"            double sign = {name}_reversed(i < {n}_NU ? i : {n}_NU - 1, "
            f"j < {n}_NV ? j : {n}_NV - 1) ? -1.0 : 1.0;",
            "            double n[3] = {sign * (yu * zv - zu * yv), sign * (zu * xv - xu * zv),",
            "                           sign * (xu * yv - yu * xv)};",
            f"            unit(n, {name}_normal[i][j]);",
        ]  # fmt: skip
    elif code.normal == "formula":
        nx, ny, nz = (f.code(SYNTAX) for f in code.normal_formulas)
        lines += [
            f"            double n[3] = {{{nx},",
            f"                           {ny},",
            f"                           {nz}}};",
            f"            unit(n, {name}_normal[i][j]);",
        ]
    lines += ["        }", "    }"]
    fix = code.fix
    for i, normal in fix.rows:
        lines.append(f"    for (int j = 0; j <= {n}_NV; j++)  /* the pole u = row {i} */")
        lines.append(f"        set3({name}_normal[{i}][j], {', '.join(_num(c) for c in normal)});")
    for j, normal in fix.columns:
        lines.append(f"    for (int i = 0; i <= {n}_NU; i++)  /* the pole v = column {j} */")
        lines.append(f"        set3({name}_normal[i][{j}], {', '.join(_num(c) for c in normal)});")
    for i, j, normal in fix.points:
        lines.append(f"    set3({name}_normal[{i}][{j}], {', '.join(_num(c) for c in normal)});"
                     "  /* a singular point */")
    vertex = {
        "none": f"glVertex3fv({name}_point[a][b])",
        "faceted": f"glVertex3fv({name}_point[a][b])",
    }.get(code.normal, f"glNormal3fv({name}_normal[a][b]); glVertex3fv({name}_point[a][b])")
    lines += [
        "}",
        "",
        "/* Triangle (i0, j0), (i1, j1), (i2, j2) of the grid, counter-clockwise from outside. */",
        f"static void {name}_triangle(int i0, int j0, int i1, int j1, int i2, int j2)",
        "{",
    ]  # fmt: skip
    if code.normal == "faceted":
        lines.append(f"    face_normal({name}_point[i0][j0], {name}_point[i1][j1], "
                     f"{name}_point[i2][j2]);")
    lines += [
        "    int corner[3][2] = {{i0, j0}, {i1, j1}, {i2, j2}};",
        "    for (int k = 0; k < 3; k++) {",
        "        int a = corner[k][0], b = corner[k][1];",
        f"        {vertex};",
        "    }",
        "}",
        "",
        f"static void {name}_draw(void)",
        "{",
    ]
    if code.normal == "none":
        lines.append("    glNormal3f(0.0f, 0.0f, 1.0f);  /* normals: none, GL's default normal */")
    lines += [
        "    glBegin(GL_TRIANGLES);",
        f"    for (int i = 0; i < {n}_NU; i++) {{",
        f"        for (int j = 0; j < {n}_NV; j++) {{",
        f"            if (!{name}_reversed(i, j)) {{",
        f"                {name}_triangle(i, j, i + 1, j, i + 1, j + 1);",
        f"                {name}_triangle(i, j, i + 1, j + 1, i, j + 1);",
        "            } else {",
        f"                {name}_triangle(i, j, i + 1, j + 1, i + 1, j);",
        f"                {name}_triangle(i, j, i, j + 1, i + 1, j + 1);",
        "            }",
        "        }",
        "    }",
        "    glEnd();",
        "}",
    ]
    return lines


def _parameter(low: float, high: float, index: str, steps: str) -> str:
    """The grid's parameter at `index` of `steps`, its last sample exactly `high`."""
    if (low, high) == (0.0, 1.0):
        return f"(double){index} / {steps}"
    return (f"{index} == {steps} ? {_num(high)} : {_num(low)} + ({_num(high)} - {_num(low)}) * "
            f"((double){index} / {steps})")  # fmt: skip


def _reversed_body(code: GridShape) -> list[str]:
    """The body of `NAME_reversed(i, j)`: a test on the reversed rectangles, with only the
    bounds that cut something (C warns of an unused parameter)."""
    tests, used = [], set()
    for i0, i1, j0, j1 in code.reversed_cells:
        parts = [f"{var} >= {lo}" for var, lo in (("i", i0), ("j", j0)) if lo > 0]
        parts += [f"{var} < {hi}" for var, hi, n in (("i", i1, code.nu), ("j", j1, code.nv))
                  if hi < n]  # fmt: skip
        used |= {p[0] for p in parts}
        tests.append("(" + " && ".join(parts) + ")" if parts else "1")
    lines = [f"    (void){var};" for var in ("i", "j") if var not in used]
    return [*lines, f"    return {' || '.join(tests) or '0'};"]


def _rows(values: np.ndarray, fmt: str) -> list[str]:
    return ["    {" + ", ".join(fmt % c for c in row) + "}," for row in values]


def _arrays(name: str, code: ArrayShape) -> list[str]:
    v, t = len(code.positions), len(code.triangles)
    return [
        f"static const GLfloat {name}_positions[{v}][3] = {{  /* object space */",
        *_rows(code.positions, "%.9g"),
        "};",
        f"static const GLfloat {name}_normals[{v}][3] = {{",
        *_rows(code.normals, "%.9g"),
        "};",
        f"static const GLuint {name}_triangles[{t}][3] = {{  /* counter-clockwise from outside */",
        *_rows(code.triangles, "%d"),
        "};",
        f"static GLuint {name}_list;",
        "",
        f"static void {name}_build(void) {{ }}",
        "",
        f"static void {name}_draw(void)",
        "{",
        "    glBegin(GL_TRIANGLES);",
        f"    for (int t = 0; t < {t}; t++) {{",
        "        for (int k = 0; k < 3; k++) {",
        f"            GLuint a = {name}_triangles[t][k];",
        f"            glNormal3fv({name}_normals[a]);",
        f"            glVertex3fv({name}_positions[a]);",
        "        }",
        "    }",
        "    glEnd();",
        "}",
    ]  # fmt: skip


def _shape(shape: gl1.ShapeDef) -> list[str]:
    code = shape.code
    if isinstance(code, GlutTeapot):
        return []
    head = _comment(f"{shape.key}: {shape.description}\n{code.comment}", "")
    body = _grid(shape.name, code) if isinstance(code, GridShape) else _arrays(shape.name, code)
    return [*head, *body, ""]


# --- the program ----------------------------------------------------------------------------


def _header(program: gl1.Program, output: str) -> list[str]:
    name = output.rsplit("/", 1)[-1]
    stem = name[:-2] if name.endswith(".c") else name
    lines = [
        f"{program.title}",
        "",
        f"Written by `eggscene export {program.source} -o {name}`: the scene as the exercise's",
        "program, OpenGL 1.x lighting with GLUT (freeglut). Build and run:",
        "",
        f"    cc {name} -o {stem} -lglut -lGLU -lGL -lm",
        f"    ./{stem}                      drag with the bound mouse buttons; Esc quits",
        f"    ./{stem} --snapshot OUT.ppm   draw one frame at the window size into a binary PPM",
        f"    ./{stem} --time T             hold the animation at T seconds",
    ]  # fmt: skip
    if program.notes:
        lines += ["", "What OpenGL 1.x cannot do here, and what this program draws instead:"]
        for note in program.notes:
            lines.append(f"  {note.key}: {note.message}.")
        sets = " ".join(f"--set {s}" for s in program.settings)
        lines += ["eggscene draws what this program draws with", f"    eggscene render "
                  f"{program.source} {sets} -o same.png"]  # fmt: skip
    return _comment("\n".join(lines), "")


CONSTANTS = """#define PI 3.14159265358979323846
#define DEG (PI / 180.0)  /* radians per degree */
"""

UNIT = """
/* n / |n| into out; a zero (or not finite) normal stays as it is. */
static void unit(const double n[3], GLfloat out[3])
{
    double length = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        out[k] = (GLfloat)(length > 0.0 ? n[k] / length : n[k]);
}
"""

SET3 = """
static void set3(GLfloat out[3], double x, double y, double z)
{
    out[0] = (GLfloat)x;
    out[1] = (GLfloat)y;
    out[2] = (GLfloat)z;
}
"""

FACE_NORMAL = """
/* The triangle's own normal, (b - a) x (c - a): normals: faceted. */
static void face_normal(const GLfloat a[3], const GLfloat b[3], const GLfloat c[3])
{
    double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    double f[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double n[3] = {e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
    GLfloat out[3];
    unit(n, out);
    glNormal3fv(out);
}
"""


def _helpers(program: gl1.Program) -> list[str]:
    """The helper functions the shapes use (C warns of an unused static function)."""
    grids = [s.code for s in program.shapes if isinstance(s.code, GridShape)]
    modes = {g.normal for g in grids}
    out = [CONSTANTS]
    if modes & {"formula", "derived", "faceted"}:
        out.append(UNIT)
    if any(g.fix for g in grids):
        out.append(SET3)
    if "faceted" in modes:
        out.append(FACE_NORMAL)
    return out


def write(program: gl1.Program, output: str = "lab.c") -> str:
    """The C source of `program`."""
    w, h = program.size
    lines = [*_header(program, output), ""]
    lines += [
        "#include <GL/glut.h>",
        "#include <math.h>",
        "#include <stdio.h>",
        "#include <stdlib.h>",
        "#include <string.h>",
        "",
        *_helpers(program),
    ]
    lines.append(f"static int window_width = {w}, window_height = {h};  /* window.size */")
    lines.append(f"static double start_time = {_num(program.start_time)};  /* seconds */")
    lines += [
        "static int hold_time = 0;  /* --time T: the animation held at T */",
        "static const char *snapshot_path = NULL;  /* --snapshot OUT.ppm */",
        "static int drag_button = -1, drag_x, drag_y;  /* the button held, where it was */",
        "",
    ]
    if program.states:
        lines.append("/* What the mouse moves, degrees (the exercise's azimuth and elevation) */")
        for s in program.states:
            lines.append(f"static double {s.name} = {_num(s.value)};  /* {s.key} */")
        lines.append("")
    for shape in program.shapes:
        lines += _shape(shape)
    lines += ["/* MyInit: the light model, the lights and the shading, set once. */",
              "static void MyInit(void)", "{"]
    lines += statements(program.setup, program)
    for shape in program.shapes:
        if isinstance(shape.code, GlutTeapot):
            continue
        lines += [f"    {shape.name}_build();",
                  f"    {shape.name}_list = glGenLists(1);  /* drawn once into a display list */",
                  f"    glNewList({shape.name}_list, GL_COMPILE);",
                  f"    {shape.name}_draw();", "    glEndList();"]  # fmt: skip
    lines += ["}", ""]
    lines += [
        "static double now(void)  /* the animation time, seconds */",
        "{",
        "    if (hold_time)",
        "        return start_time;",
        "    return start_time + glutGet(GLUT_ELAPSED_TIME) / 1000.0;",
        "}",
        "",
        "/* One frame as a binary PPM, top row first (glReadPixels starts at the bottom). */",
        "static void write_snapshot(const char *path)",
        "{",
        "    int w = glutGet(GLUT_WINDOW_WIDTH), h = glutGet(GLUT_WINDOW_HEIGHT);",
        "    unsigned char *pixels = malloc((size_t)w * h * 3);",
        "    FILE *out = fopen(path, \"wb\");",
        "    if (pixels == NULL || out == NULL) {",
        "        fprintf(stderr, \"cannot write %s\\n\", path);",
        "        exit(1);",
        "    }",
        "    glPixelStorei(GL_PACK_ALIGNMENT, 1);",
        "    glReadBuffer(GL_BACK);",
        "    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, pixels);",
        "    fprintf(out, \"P6\\n%d %d\\n255\\n\", w, h);",
        "    for (int y = h - 1; y >= 0; y--)",
        "        fwrite(pixels + (size_t)y * w * 3, 1, (size_t)w * 3, out);",
        "    if (fclose(out) != 0) {",
        "        fprintf(stderr, \"cannot write %s\\n\", path);",
        "        exit(1);",
        "    }",
        "    free(pixels);",
        "}",
        "",
        "/* RenderScene: the camera, the lights where they are now, and the objects. */",
        "static void RenderScene(void)",
        "{",
        "    double t = now();",
        "    (void)t;",
        "    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);",
        "    glMatrixMode(GL_MODELVIEW);",
        "    glLoadIdentity();",
    ]
    lines += statements(program.camera, program)
    lines.append("    /* the lights, world space: set with the camera's matrix loaded */")
    lines += statements(program.lights, program)
    lines += statements(program.objects, program)
    lines += [
        "    if (snapshot_path != NULL) {",
        "        glFinish();",
        "        write_snapshot(snapshot_path);",
        "        exit(0);",
        "    }",
        "    glutSwapBuffers();",
        "}",
        "",
        "static void ChangeSize(int w, int h)",
        "{",
        "    double aspect = (double)w / (h > 0 ? h : 1);",
        "    window_width = w;",
        "    window_height = h;",
        "    glViewport(0, 0, w, h);",
        "    glMatrixMode(GL_PROJECTION);",
        "    glLoadIdentity();",
    ]
    lines += statements(program.projection, program)
    lines += [
        "    glMatrixMode(GL_MODELVIEW);",
        "}",
        "",
        "static void Mouse(int button, int state, int x, int y)",
        "{",
        "    drag_button = state == GLUT_DOWN ? button : -1;",
        "    drag_x = x;",
        "    drag_y = y;",
        "}",
        "",
        "/* The exercise's drag: horizontal motion turns the azimuth, vertical the elevation. */",
        "static void Motion(int x, int y)",
        "{",
        "    int dx = x - drag_x, dy = y - drag_y;",
        "    (void)dx;",
        "    (void)dy;",
        "    drag_x = x;",
        "    drag_y = y;",
    ]
    for d in program.drags:
        lines += [
            f"    if (drag_button == {BUTTONS[d.button]}) {{  /* {d.key} */",
            f"        {d.azimuth} += dx * {_num(d.degrees_per_pixel)};",
            f"        {d.elevation} -= dy * {_num(d.degrees_per_pixel)};  /* up is up */",
            "    }",
        ]
    lines += [
        "    glutPostRedisplay();",
        "}",
        "",
        "static void Keyboard(unsigned char key, int x, int y)",
        "{",
        "    (void)x;",
        "    (void)y;",
        "    if (key == 27)  /* Esc */",
        "        exit(0);",
        "}",
        "",
    ]
    if program.animated:
        lines += [
            "static void Timer(int value)  /* the animation: a frame about every 16 ms */",
            "{",
            "    glutPostRedisplay();",
            "    glutTimerFunc(16, Timer, value);",
            "}",
            "",
        ]
    lines += [
        "int main(int argc, char **argv)",
        "{",
        "    glutInit(&argc, argv);",
        "    for (int k = 1; k < argc; k++) {",
        "        if (strcmp(argv[k], \"--snapshot\") == 0 && k + 1 < argc) {",
        "            snapshot_path = argv[++k];",
        "        } else if (strcmp(argv[k], \"--time\") == 0 && k + 1 < argc) {",
        "            start_time = atof(argv[++k]);",
        "            hold_time = 1;",
        "        } else {",
        "            fprintf(stderr, \"usage: %s [--snapshot OUT.ppm] [--time T]\\n\", argv[0]);",
        "            return 2;",
        "        }",
        "    }",
        "    if (snapshot_path != NULL)",
        "        hold_time = 1;  /* the snapshot is the frame at the start time */",
        "    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);",
        "    glutInitWindowSize(window_width, window_height);",
        f"    glutCreateWindow({_c_string(program.title)});",
        "    MyInit();",
        "    glutDisplayFunc(RenderScene);",
        "    glutReshapeFunc(ChangeSize);",
        "    glutMouseFunc(Mouse);",
        "    glutMotionFunc(Motion);",
        "    glutKeyboardFunc(Keyboard);",
    ]
    if program.animated:
        lines.append("    if (snapshot_path == NULL && !hold_time)")
        lines.append("        glutTimerFunc(16, Timer, 0);")
    lines += ["    glutMainLoop();", "    return 0;", "}", ""]
    return "\n".join(lines)


def _c_string(text: str) -> str:
    """A C string literal of `text`, its UTF-8 bytes beyond ASCII as escapes (each closing
    its literal, so that a hex digit after it is not read into the escape)."""
    out = []
    for byte in text.replace("\n", " ").encode("utf-8"):
        ch = chr(byte)
        out.append("\\" + ch if ch in '"\\' else ch if 32 <= byte < 127 else f'\\x{byte:02x}""')
    return '"' + "".join(out) + '"'
