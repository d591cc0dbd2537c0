"""`eggscene grade --report DIR`: one self-contained HTML page per graded file (its pictures
inlined as PNG), for each finding the student's picture of the scene where it shows, the
reference's, their difference (x4), NVIDIA's FLIP error map of the two (with the optional
`flip-evaluator`, the `flip` extra) and the exercise's Fig. 2 at the finding's pixel
(`explain_plot`); and an index page."""

from __future__ import annotations

import base64
import html
import io
import os
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from eggscene.commands.common import write_atomically
from eggscene.grade import scenes

DIFFERENCE_GAIN = 4  # a 16-level difference is drawn as 64: visible on a black page


def _png(image: np.ndarray) -> str:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(image)).save(buffer, format="PNG")
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode("ascii")


def _figure_2(student: np.ndarray, scene_name: str, model: str, pixel: Sequence[int]
              ) -> str | None:
    """Fig. 2 (N, V, L, R or H) at `pixel` on the student's picture, as a data URL; None
    without matplotlib (the `plot` extra)."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return None
    from eggscene.commands.explain_plot import plot
    from eggscene.cpu.explain import explain

    scene = scenes.scene(scene_name, model, None)
    explanations = explain(scene, [tuple(pixel)], scenes.SIZE)
    with tempfile.TemporaryDirectory(prefix="eggscene-report-") as folder:
        path = os.path.join(folder, "fig2.png")
        plot(student, scene, explanations, path)
        data = Path(path).read_bytes()
    return "data:image/png;base64," + base64.b64encode(data).decode("ascii")


def _flip(student: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, float] | None:
    """NVIDIA's FLIP of the student's picture against the reference's: its error map in the
    magma colours, (H, W, 3) uint8, and its mean (0: alike, 1: as different as can be seen);
    None without flip-evaluator. What a viewer sees differ, where `difference` shows levels."""
    try:
        import flip_evaluator
    except ImportError:
        return None
    # the pictures are display values, as the exercise writes them: FLIP's sRGB LDR input
    error_map, mean, _ = flip_evaluator.evaluate(
        reference[..., :3].astype(np.float32) / 255, student[..., :3].astype(np.float32) / 255,
        "LDR")  # fmt: skip
    return np.clip(np.asarray(error_map) * 255 + 0.5, 0, 255).astype(np.uint8), float(mean)


_STYLE = """body{font:15px/1.4 system-ui,sans-serif;margin:2em;background:#fafafa;color:#222}
h1{font-size:1.4em}.finding{margin:1.5em 0;padding:1em;background:#fff;border:1px solid #ddd}
.pictures{display:flex;gap:1em;flex-wrap:wrap}figure{margin:0;text-align:center}
figure img{width:256px;image-rendering:pixelated;border:1px solid #ccc}
.fig2 img{width:320px;image-rendering:auto}code{background:#eee;padding:0 .2em}
.pass{color:#17702a}.fail{color:#a4161a}pre{white-space:pre-wrap;background:#fff;padding:1em}"""


def page(result: dict, pictures: Mapping[str, Mapping[str, np.ndarray]], model: str) -> str:
    """The HTML page of one file's result."""
    name = html.escape(result["file"])
    out = [f"<!doctype html><meta charset=utf-8><title>{name}: light_term graded</title>",
           f"<style>{_STYLE}</style>", f"<h1>{name}</h1>"]  # fmt: skip
    if result["error"]:
        out.append(f"<p class=fail>Does not grade (score 0):</p><pre>"
                   f"{html.escape(result['error'])}</pre>")
        return "\n".join(out)
    verdict = "passed" if result["passed"] else f"{len(result['findings'])} mistake(s)"
    out.append(f"<p class={'pass' if result['passed'] else 'fail'}>{verdict}, score "
               f"{result['score']} / 100, graded against the {html.escape(model)} model</p>")
    for i, f in enumerate(result["findings"], start=1):
        x, y = f["pixel"]
        out.append(f"<div class=finding><h2>{i}. <code>{html.escape(f['mistake'])}</code></h2>"
                   f"<p>{html.escape(f['message'])}</p><p>scene <b>{html.escape(f['scene'])}"
                   f"</b>, light <b>{html.escape(f['light'])}</b>, pixel {x},{y}: expected "
                   f"{tuple(f['expected'])}, got {tuple(f['got'])}</p>")
        images = pictures.get(f["scene"])
        if images is not None:
            student, reference = images["student"], images["reference"]
            diff = np.abs(student.astype(int) - reference.astype(int)) * DIFFERENCE_GAIN
            marked = [_mark(im, x, y) for im in (student, reference)]
            figures = [("the student's", marked[0]), ("the reference's", marked[1]),
                       (f"difference x{DIFFERENCE_GAIN}", _mark(np.clip(diff, 0, 255)
                                                               .astype(np.uint8), x, y))]
            flip = _flip(student, reference)
            if flip is not None:
                figures.append((f"FLIP {flip[1]:.3f} (NVIDIA; 0 alike)", _mark(flip[0], x, y)))
            out.append("<div class=pictures>")
            out += [f"<figure><img src='{_png(im)}' alt='{html.escape(what)}'><figcaption>"
                    f"{html.escape(what)}</figcaption></figure>" for what, im in figures]
            if flip is None:
                out.append("<p>(FLIP's error map needs NVIDIA's flip-evaluator: pip install "
                           "'eggscene[flip]')</p>")
            fig2 = _figure_2(student, f["scene"], model, (x, y))
            if fig2 is not None:
                out.append(f"<figure class=fig2><img src='{fig2}' alt='Fig. 2'><figcaption>"
                           "Fig. 2 at the pixel: N, V, L and R (or H)</figcaption></figure>")
            else:
                out.append("<p>(Fig. 2 needs matplotlib: pip install matplotlib)</p>")
            out.append("</div>")
        out.append("</div>")
    return "\n".join(out)


def _mark(image: np.ndarray, x: int, y: int) -> np.ndarray:
    """`image` with a red ring of radius 4 around pixel (x, y)."""
    out = image.copy()
    height, width = out.shape[:2]
    for a in np.linspace(0, 2 * np.pi, 48, endpoint=False):
        px, py = int(round(x + 4 * np.cos(a))), int(round(y + 4 * np.sin(a)))
        if 0 <= px < width and 0 <= py < height:
            out[py, px] = (255, 40, 40)
    return out


def write_report(folder: str, results: Sequence[dict],
                 pictures: Mapping[str, Mapping[str, Mapping[str, np.ndarray]]],
                 model: str) -> None:
    """A page per result, `DIR/<n>-<stem>.html`, and `DIR/index.html` linking them."""
    os.makedirs(folder, exist_ok=True)
    rows = []
    for n, result in enumerate(results, start=1):
        name = f"{n:03d}-{Path(result['file']).stem}.html"
        text = page(result, pictures.get(result["file"], {}), model)
        write_atomically(os.path.join(folder, name), lambda f, t=text: f.write(t.encode()))
        verdict = "error" if result["error"] else ("passed" if result["passed"] else
                                                   ", ".join(x["mistake"] for x in
                                                             result["findings"]))
        rows.append(f"<tr><td><a href='{name}'>{html.escape(result['file'])}</a></td>"
                    f"<td>{result['score']}</td><td>{html.escape(verdict)}</td></tr>")
    index = (f"<!doctype html><meta charset=utf-8><title>light_term grades</title><style>"
             f"{_STYLE}</style><h1>light_term grades</h1><table><tr><th>file</th><th>score"
             f"</th><th>mistakes</th></tr>{''.join(rows)}</table>")
    write_atomically(os.path.join(folder, "index.html"), lambda f: f.write(index.encode()))
