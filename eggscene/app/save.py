"""`Ctrl+S`: the live light orbits and camera written back into the scene file, changing only
those numbers' characters: the edit is made in the text at the places PyYAML gives its nodes
(a round trip through a YAML library would re-emit flow lists, CRLF and indentation).

No pyglet: the window calls `save(path, loaded_text, controls)` and shows what it returns.
Angles are written in degrees, rounded to `DECIMALS`; the live controllers are then set to
exactly what was written, so that the reload the write causes moves nothing.
"""

from __future__ import annotations

import dataclasses
import math
import os
import shlex
from dataclasses import dataclass
from pathlib import Path

import yaml

from eggscene.app.controllers import CameraOrbit, SceneControls
from eggscene.app.hud import degrees, signed_degrees
from eggscene.config.yamltree import MAX_FILE_BYTES
from eggscene.files import Unreadable, Unwritable, read_regular, write_atomically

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


class Unsaved(Exception):
    """Why the values cannot be written into the text in place (`message`)."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


def number_text(value: float) -> str:
    """`value` as YAML 1.1 reads it back as the same number (PyYAML's floats need a dot:
    `1e-05` would be a string)."""
    if isinstance(value, int) or float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    text = repr(float(value))
    mantissa, e, exponent = text.partition("e")
    return f"{mantissa if '.' in mantissa else mantissa + '.0'}{e}{exponent}"


def _text_of(value: object) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(number_text(v) for v in value) + "]"
    return number_text(value)  # type: ignore[arg-type]


def _references(root: yaml.Node) -> dict[int, int]:
    """How many times each node is reached from `root`: more than once through an alias."""
    seen: dict[int, int] = {}
    stack = [root]
    while stack:
        node = stack.pop()
        seen[id(node)] = seen.get(id(node), 0) + 1
        if seen[id(node)] > 1:
            continue
        if isinstance(node, yaml.MappingNode):
            stack.extend(x for pair in node.value for x in pair)
        elif isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
    return seen


class _Editor:
    """Edits of one text at the places of its YAML nodes; nothing else is touched."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.newline = "\r\n" if "\r\n" in text else "\n"
        try:
            self.root = yaml.compose(text, Loader=yaml.SafeLoader)
        except yaml.YAMLError as error:
            raise Unsaved(f"it does not parse now: {error}") from None
        self.counts = _references(self.root) if self.root is not None else {}
        self.edits: list[tuple[int, int, str]] = []

    def shared(self, node: yaml.Node, what: str) -> None:
        """Unsaved if `node` is reached through an alias too: an edit would change it
        everywhere the anchor is used."""
        if self.counts.get(id(node), 0) > 1:
            raise Unsaved(f"{what} is shared through a YAML anchor (line "
                          f"{node.start_mark.line + 1}) and would change everywhere it is used")

    def get(self, mapping: yaml.Node, key: str) -> yaml.Node | None:
        """`key`'s own value in `mapping` (not one a merge key `<<` brings)."""
        for k, v in mapping.value:
            if isinstance(k, yaml.ScalarNode) and k.value == key:
                return v
        return None

    def replace(self, node: yaml.Node, text: str) -> None:
        self.edits.append((node.start_mark.index, node.end_mark.index, text))

    def insert(self, mapping: yaml.MappingNode, key: str, text: str) -> None:
        """`key: text` added to `mapping`, as its first entry, in its style."""
        if mapping.flow_style:
            at = mapping.start_mark.index + 1
            self.edits.append((at, at, f"{key}: {text}" + (", " if mapping.value else "")))
            return
        if not mapping.value:
            raise Unsaved(f"there is no place for {key} in the file's mapping")
        first = mapping.value[0][0]
        at = first.start_mark.index
        self.edits.append((at, at, f"{key}: {text}{self.newline}{' ' * first.start_mark.column}"))

    def append(self, text: str) -> None:
        end = len(self.text)
        lead = "" if not self.text or self.text.endswith("\n") else self.newline
        self.edits.append((end, end, lead + text.replace("\n", self.newline)))

    def result(self) -> str:
        out, last = self.text, None
        for start, end, text in sorted(self.edits, reverse=True):
            if last is not None and end > last:
                raise Unsaved("two values overlap in the file")
            out, last = out[:start] + text + out[end:], start
        return out


def _light_entry(editor: _Editor, name: str, index: int) -> yaml.Node:
    lights = editor.get(editor.root, "lights")
    if not isinstance(lights, yaml.SequenceNode):
        raise Unsaved("its lights are not a list here")
    editor.shared(lights, "lights")
    for entry in lights.value:
        if isinstance(entry, yaml.MappingNode):
            named = editor.get(entry, "name")
            if isinstance(named, yaml.ScalarNode) and named.value == name:
                return entry
    if index < len(lights.value):
        return lights.value[index]
    raise Unsaved(f"no light {name!r} in the file")


def rewritten(text: str, controls: SceneControls, found: dict[tuple[object, ...], object]) -> str:
    """`text` (the scene file) with the `found` values put in place, character for character
    everywhere else: line endings, flow and block styles, indentation, comments and quoting
    stay as written (a key the file did not have is added beside its siblings). A value
    shared through an anchor is refused (`Unsaved`); one that a merge key `<<` gives is
    written as this mapping's own key, which overrides the merge here and nowhere else. The
    result must load as `text` with exactly the `found` values changed, or it is refused."""
    editor = _Editor(text)
    if not isinstance(editor.root, yaml.MappingNode):
        raise Unsaved("it is not a mapping")
    names = [light.name for light in controls.scene.lights]
    for keys, value in found.items():
        place = ".".join(str(k) for k in keys)
        if keys[0] == "lights":
            entry = _light_entry(editor, str(keys[1]), names.index(str(keys[1])))
            editor.shared(entry, f"the light {keys[1]}")
            orbit = editor.get(entry, "orbit")
            if not isinstance(orbit, yaml.MappingNode):
                raise Unsaved(f"{place}: the light has no orbit mapping of its own")
            editor.shared(orbit, f"{keys[1]}'s orbit")
            _put(editor, orbit, str(keys[3]), value, place)
        else:
            camera = editor.get(editor.root, "camera")
            if camera is None:
                editor.append(f"camera:\n  {keys[1]}: {_text_of(value)}\n")
                continue
            if not isinstance(camera, yaml.MappingNode):
                raise Unsaved("its camera is not a mapping")
            editor.shared(camera, "the camera")
            _put(editor, camera, str(keys[1]), value, place)
    out = editor.result()
    _verify(text, out, controls, found)
    return out


def _put(editor: _Editor, mapping: yaml.MappingNode, key: str, value: object,
         place: str) -> None:  # fmt: skip
    node = editor.get(mapping, key)
    if node is None:
        editor.insert(mapping, key, _text_of(value))
        return
    editor.shared(node, place)
    items = node.value if isinstance(node, yaml.SequenceNode) else []
    if isinstance(value, list) and len(items) == len(value) and all(
            isinstance(x, yaml.ScalarNode) for x in items):  # fmt: skip
        for item, v in zip(items, value, strict=True):  # each number in its place
            editor.shared(item, place)
            editor.replace(item, number_text(v))
    elif isinstance(node, yaml.ScalarNode) or isinstance(value, list) and node.flow_style:
        editor.replace(node, _text_of(value))
    else:
        raise Unsaved(f"{place} is not written as a number or a list of numbers")


def _verify(before: str, after: str, controls: SceneControls,
            found: dict[tuple[object, ...], object]) -> None:  # fmt: skip
    """Unsaved unless `after` loads as `before` with exactly the `found` values changed."""
    expected = yaml.safe_load(before)
    names = [light.name for light in controls.scene.lights]
    for keys, value in found.items():
        if keys[0] == "lights":
            entries = expected["lights"]
            entry = next((e for e in entries if isinstance(e, dict)
                          and e.get("name") == keys[1]), None)  # fmt: skip
            entry = entries[names.index(str(keys[1]))] if entry is None else entry
            entry["orbit"][keys[3]] = value
        else:
            expected.setdefault("camera", {})[keys[1]] = value
    try:
        got = yaml.safe_load(after)
    except yaml.YAMLError:
        got = None
    if got != expected:
        raise Unsaved("the edit would change more than the dragged values")


def read_text(path: Path, strict: bool = False) -> str:
    """The scene file's text as it is on disk, line endings as they are (CRLF stays CRLF, as
    the edit keeps them), read by the loader's bounded reader; '' if it cannot be read (then
    Ctrl+S refuses), or with `strict` ValueError (not UTF-8, not a regular file...)."""
    try:
        return read_regular(path, MAX_FILE_BYTES, "scene", "").decode("utf-8")
    except Unreadable as error:
        if strict:
            raise ValueError(error.message) from None
    except UnicodeDecodeError:
        if strict:
            raise
    return ""


def writable(path: Path) -> bool:
    """Whether the user means the file to be written: a write bit in its mode (root may write
    anything, but a file made read-only says no to everyone) and the system agrees, for the
    file (through a link: its target) and the folder the new one is made in."""
    target = Path(os.path.realpath(path))
    try:
        mode = target.stat().st_mode
    except OSError:
        return False
    return bool(mode & 0o222) and os.access(target, os.W_OK) and os.access(target.parent,
                                                                           os.W_OK)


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
        current: str | None = read_text(path, strict=True)
    except ValueError:  # gone, not UTF-8 now, over the limit: not what was loaded
        current = None
    if current != loaded_text:
        return Saved(False, f"not saved: {path} changed on disk since it was loaded", line)
    if not writable(path):
        return Saved(False, f"not saved: {path} is read-only; the same as options on stdout",
                     line)  # fmt: skip
    try:
        text = rewritten(current, controls, found)
    except Unsaved as error:
        return Saved(False, f"not saved: {error.message}; the same as options on stdout",
                     line)  # fmt: skip
    try:
        write_atomically(path, lambda f: f.write(text.encode("utf-8")))
    except (OSError, Unwritable) as error:
        reason = getattr(error, "strerror", None) or getattr(error, "message", str(error))
        return Saved(False, f"not saved: {reason}: {path}", line)
    snap(controls, found)
    return Saved(True, f"saved {len(found)} value(s) to {path}", line, text)
