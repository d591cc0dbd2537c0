"""`eggscene grade`: the command's arguments and exit codes (grading itself: tests/gl/)."""

from __future__ import annotations

from eggscene.cli import main


def test_template_prints_the_documented_signature(capsys):
    assert main(["grade", "--template"]) == 0
    out = capsys.readouterr().out
    assert "vec3 light_term(Light light, Material m, vec3 P, vec3 N, vec3 V)" in out
    for member in ("cos_cutoff", "spot_direction", "quadratic", "shininess", "ke"):
        assert member in out


def test_no_file_is_a_usage_error(capsys):
    assert main(["grade"]) == 2
