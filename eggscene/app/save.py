"""`Ctrl+S`: the live light orbits and camera written back into the scene file, changing only
those numbers (ruamel.yaml's round trip keeps the comments, the order and the flow style).

No pyglet: the window calls `save(path, loaded_text, controls)` and shows what it returns.
Angles are written in degrees, rounded to `DECIMALS`; the live controllers are then set to
exactly what was written, so that the reload the write causes moves nothing.
"""

from __future__ import annotations

import dataclasses
import io
import math
import os
import shlex
import tempfile
from dataclasses import dataclass
from pathlib import Path

from eggscene.app.controllers import CameraOrbit, SceneControls
from eggscene.app.hud import degrees, signed_degrees

DECIMALS = 4  # degrees to 1e-4 (a 0.2 mm step at 100 m) and lengths to 1e-4 units


@dataclass(frozen=True)
class Saved:
    """What Ctrl+S did: `written` (the file was changed), `message` for the window, and the
    `--set` line that gives the same scene without writing (stdout, for a read-only file)."""

    written: bool
    message: str
    set_line: str = ""
    text: str = ""  # the file's new text, when written


def _number(value: float) -> float | int:
    rounded = round(value, DECIMALS)
    return int(rounded) if rounded == int(rounded) and abs(rounded) < 1e15 else rounded


def changes(controls: SceneControls) -> dict[tuple[object, ...], object]:
    """(YAML path) -> value of every orbit angle, radius and camera place that differs from the
    file's scene, rounded as written. Light paths use the light's name."""
    scene = controls.scene
    found: dict[tuple[object, ...], object] = {}
    for light in scene.lights:
        c = controls.lights.get(light.name)
        if c is None or light.orbit is None:
            continue
        o = light.orbit
        live = {"azimuth": _number(degrees(c.azimuth)),
                "elevation": _number(signed_degrees(c.elevation)),
                "radius": _number(c.radius)}  # fmt: skip
        file = {"azimuth": _number(degrees(o.azimuth)),
                "elevation": _number(signed_degrees(o.elevation)),
                "radius": _number(o.radius)}  # fmt: skip
        for key, value in live.items():
            if value != file[key]:
                found[("lights", light.name, "orbit", key)] = value
    camera = controls.camera
    for key, live_point, file_point in (
        ("eye", camera.eye(), scene.camera.eye),
        ("target", camera.target, scene.camera.target),
    ):
        live = [_number(float(v)) for v in live_point]
        if live != [_number(float(v)) for v in file_point]:
            found[("camera", key)] = live
    return found


def set_line(path: Path, found: dict[tuple[object, ...], object]) -> str:
    """The `eggscene run` command line that shows the same scene without writing the file."""
    words = ["eggscene", "run", str(path)]
    for keys, value in found.items():
        text = f"[{', '.join(str(v) for v in value)}]" if isinstance(value, list) else str(value)
        words += ["--set", f"{'.'.join(str(k) for k in keys)}={text}"]
    return shlex.join(words)


def _entry(lights: object, name: str, index: int) -> object:
    """The file's mapping of the light `name` (by its name, else by its place)."""
    for entry in lights:
        if isinstance(entry, dict) and entry.get("name") == name:
            return entry
    return lights[index]


def _mapping_indent(text: str) -> int:
    """How far the file indents a mapping inside a mapping (2 unless it shows otherwise)."""
    previous = ""
    for line in text.splitlines():
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if (
            previous.endswith(":")
            and not previous.lstrip().startswith("-")
            and not previous[:1].isspace()
        ):
            width = len(line) - len(line.lstrip())
            if width and not stripped.startswith("-"):
                return width
        previous = line.rstrip()
    return 2


def rewritten(text: str, controls: SceneControls, found: dict[tuple[object, ...], object]) -> str:
    """`text` (the scene file) with the `found` values put in place; everything else as it was."""
    from ruamel.yaml import YAML
    from ruamel.yaml.comments import CommentedMap
    from ruamel.yaml.util import load_yaml_guess_indent

    _, sequence, offset = load_yaml_guess_indent(text)
    yaml = YAML()  # round trip
    yaml.preserve_quotes = True
    yaml.width = 4096  # never re-wrap a line
    # The file's own indentation: "  - name: egg" is a sequence of indent 4, its dash at 2
    yaml.indent(mapping=_mapping_indent(text), sequence=sequence or 2, offset=offset or 0)
    data = yaml.load(text)
    names = [light.name for light in controls.scene.lights]
    for keys, value in found.items():
        if keys[0] == "lights":
            entry = _entry(data["lights"], keys[1], names.index(keys[1]))
            orbit = entry.setdefault("orbit", CommentedMap())
            orbit[keys[3]] = value
        else:
            camera = data.setdefault("camera", CommentedMap())
            if keys[1] in camera and len(camera[keys[1]]) == len(value):
                for i, v in enumerate(value):  # in place: the sequence keeps its flow style
                    camera[keys[1]][i] = v
            else:
                camera[keys[1]] = value
    out = io.StringIO()
    yaml.dump(data, out)
    return out.getvalue()


def _write_atomic(path: Path, text: str) -> None:
    """Beside the file, then renamed over it (a reader never sees half), its mode kept."""
    mode = path.stat().st_mode & 0o7777
    fd, temp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(temp, mode)
        os.replace(temp, path)
    except BaseException:
        Path(temp).unlink(missing_ok=True)
        raise


def snap(controls: SceneControls, found: dict[tuple[object, ...], object]) -> None:
    """Set the live controllers to the values as written, converted as the loader converts
    them (degrees -> radians; the camera's angles from the written eye), so that reloading
    the written file changes nothing."""
    camera = controls.camera
    for keys, value in found.items():
        if keys[0] == "lights":
            c = controls.lights[str(keys[1])]
            number = float(value)  # type: ignore[arg-type]
            setattr(c, str(keys[3]), number if keys[3] == "radius" else math.radians(number))
    place = {keys[1]: tuple(float(v) for v in value)  # type: ignore[union-attr]
             for keys, value in found.items() if keys[0] == "camera"}  # fmt: skip
    if place:
        eye = place.get("eye", tuple(float(v) for v in camera.eye()))
        target = place.get("target", tuple(float(v) for v in camera.target))
        written = CameraOrbit(dataclasses.replace(camera.camera, eye=eye, target=target))
        camera.target = written.target
        o, w = camera.orbit, written.orbit
        o.azimuth, o.elevation, o.radius = w.azimuth, w.elevation, w.radius


def save(path: Path, loaded_text: str, controls: SceneControls) -> Saved:
    """Write the live orbits and camera into `path`, which held `loaded_text` when the scene
    on screen was loaded. Refused (nothing written) when the file changed on disk since then,
    and for a file that cannot be written, for which the `--set` line says the same."""
    found = changes(controls)
    line = set_line(path, found) if found else ""
    if not found:
        return Saved(False, "nothing to save: the orbits and the camera are the file's")
    try:
        current = path.read_text(encoding="utf-8")
    except OSError as error:
        return Saved(False, f"not saved: {error.strerror}: {path}", line)
    if current != loaded_text:
        return Saved(False, f"not saved: {path} changed on disk since it was loaded", line)
    if not os.access(path, os.W_OK) or not os.access(path.parent, os.W_OK):
        return Saved(False, f"not saved: {path} is read-only; the same as options on stdout",
                     line)  # fmt: skip
    text = rewritten(current, controls, found)
    try:
        _write_atomic(path, text)
    except OSError as error:
        return Saved(False, f"not saved: {error.strerror}: {path}", line)
    snap(controls, found)
    return Saved(True, f"saved {len(found)} value(s) to {path}", line, text)
