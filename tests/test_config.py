"""The user files' schemas (contourwalk.config.schema): one source for validation, defaults and docs/scenario.md;
the YAML reader refuses what it used to accept silently."""

from __future__ import annotations

import pytest
from pydantic import ValidationError
from scenario_files import scenario, write

from contourwalk.app import cli
from contourwalk.app.scenario import load_scenario, scenario_from_dict
from contourwalk.config import schema
from contourwalk.config.errors import ConfigError
from contourwalk.config.yamlio import parse_yaml

REFERENCE = schema.__file__.rsplit("/src/", 1)[0] + "/docs/scenario.md"


def one_line_error(capsys, *args):
    rc = cli.main([str(a) for a in args])
    err = capsys.readouterr().err
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, (rc, err)
    return err.strip()


def test_the_key_reference_is_up_to_date():
    """docs/scenario.md is generated from the schemas: regenerate it with
    `python -m contourwalk.config.schema > docs/scenario.md`."""
    with open(REFERENCE, encoding="utf-8") as f:
        assert f.read() == schema.reference()


def test_the_reference_lists_every_key():
    text = schema.reference()
    for key in ("`initial.errors.contour`", "`model.foot_length`", "`controller.control_dt`", "`s_d.speeds`",
                "`disturbances.push.magnitude`", "`video.camera`", "`parameters.<path>.linspace`",
                "`constraints.clearance`", "`coefficients.z_h`"):
        assert key in text, key


@pytest.mark.parametrize("overrides, key, expected", [
    # the alternatives are the schema's keys, not the keys the file happens to have
    ({"initial.errors.contuor": 0.01}, "initial.errors.contuor", "(expected one of: position, contour, q9,"),
    ({"model.foot_lenght": 0.2}, "model.foot_lenght", "(expected one of: foot_length, foot_width,"),
    ({"disturbances.push.strength": 3}, "disturbances.push.strength", "start, duration)"),
    ({"s_d": {"type": "constant", "v0": 1}}, "s_d.v0", "(expected one of: type, v, s0)"),
])
def test_unknown_nested_keys_list_the_schemas_alternatives(tmp_path, capsys, overrides, key, expected):
    path = write(tmp_path / "s.yaml", scenario(**overrides))
    err = one_line_error(capsys, "run", "--config", path, "--no-video", "--quiet")
    assert err.startswith(f"contourwalk: {path}: {key}: unknown key ") and expected in err, err


def test_unknown_key_in_a_minimal_file(tmp_path, capsys):
    path = write(tmp_path / "s.yaml", "model:\n  foot_lenght: 0.2\n")
    err = one_line_error(capsys, "run", "--config", path, "--no-video", "--quiet")
    assert "model.foot_lenght: unknown key (expected one of: foot_length, foot_width" in err
    assert "none" not in err


@pytest.mark.parametrize("text", ["", "# only a comment\n", "\n\n   \n"])
def test_an_empty_scenario_file_is_an_error(tmp_path, capsys, text):
    path = write(tmp_path / "empty.yaml", text)
    err = one_line_error(capsys, "run", "--config", path, "--no-video", "--quiet")
    assert err == f"contourwalk: {path}: the file is empty (expected a mapping of keys; docs/scenario.md)"


def test_a_duplicate_key_is_an_error(tmp_path, capsys):
    path = write(tmp_path / "dup.yaml", "name: d\nduration: 2\ncontroller:\n  kp: 841\n  kp: 400\n")
    err = one_line_error(capsys, "run", "--config", path, "--no-video", "--quiet")
    assert err == f"contourwalk: {path}: kp: duplicate key (line 5; first on line 4)"
    with pytest.raises(ConfigError, match="duration: duplicate key"):
        parse_yaml("duration: 1\nduration: 2\n", "x.yaml")


def test_exponent_without_a_dot_is_a_number():
    assert parse_yaml("a: 1e-3\nb: 2E+2\nc: '1e-3'\n") == {"a": 1e-3, "b": 200.0, "c": "1e-3"}


def test_defaults_come_from_the_schema():
    """A file with one key runs the schema's defaults (the paper's), and the shipped paper.yaml says the same."""
    s = scenario_from_dict({"name": "x"})
    f = schema.ScenarioFile()
    assert s.file == f.model_copy(update={"name": "x"}) and s.support == f.support == "held"
    assert (s.file.controller.gains()[0] == 841.0).all() and s.s_d.params()["type"] == "paper"
    assert s.file.video.model_dump() == {"fps": 30, "width": 640, "height": 480, "camera": "follow"}
    paper = load_scenario("paper")
    assert paper.file.duration == 15.0 and paper.file.initial.error_vector()[1] == 0.02


def test_keyword_overrides():
    s = scenario_from_dict({"name": "x"}, duration=2.0, controller__kp=400.0, **{"initial.errors.contour": 0.01})
    assert s.file.duration == 2.0 and s.file.controller.gains()[0][0] == 400.0
    assert s.file.initial.error_vector()[1] == 0.01 and s.file.initial.errors.contour == 0.01
    with pytest.raises(ConfigError, match="controller.kpp: unknown key"):
        scenario_from_dict({"name": "x"}, controller__kpp=1)


def test_the_optimizer_settings_are_the_schemas():
    """gait optimize works on the validated OptimizerFile itself; a changed copy (a family member, a
    continuation step) is validated like a file."""
    from contourwalk.gaitopt.settings import load_settings, member_config, with_settings

    cfg = load_settings(None)
    assert type(cfg) is schema.OptimizerFile and cfg.constraints.clearance == schema.OptimizerFile().constraints.clearance
    member = member_config(cfg, 0.3, cfg.bounds.step_length[0])
    assert member.nominal_speed == 0.3 and member.bounds.step_length == [0.97 * 0.09, 1.03 * 0.09]
    assert member.initial.theta_end == 0.583 * 0.09 and cfg.nominal_speed == 0.6  # (a copy)
    with pytest.raises(ConfigError, match="bounds.step_length: expected \\[low, high\\] with low <= high"):
        with_settings(cfg, bounds__step_length=[0.3, 0.2])


def test_the_model_section_is_the_model_parameters():
    """A scenario's ``model`` section is the ModelParams the plant is built from: its keys, defaults (the MJCF's)
    and values; a value outside its limits is refused by the same class, in a file or in Python."""
    from contourwalk.config.mjcf import mjcf_defaults
    from contourwalk.model.biped import Biped, ModelParams

    f = schema.ScenarioFile()
    assert type(f.model) is ModelParams and f.model == ModelParams()
    for key, value in mjcf_defaults().items():
        assert getattr(ModelParams(), key) == value, key
    s = scenario_from_dict({"model": {"foot_mass": 0.4, "contact_solref": [0.004, 1.0]}})
    assert s.model == ModelParams(foot_mass=0.4, contact_solref=(0.004, 1.0)) and s.model.contact_solref == (0.004, 1.0)
    assert Biped(s.model).model.body("foot_L").mass[0] == 0.4
    with pytest.raises(ConfigError, match="model.foot_mass: expected a positive number, got -1"):
        scenario_from_dict({"model": {"foot_mass": -1}})
    with pytest.raises(ValidationError, match="foot_mass"):
        ModelParams(foot_mass=-1)
    with pytest.raises(ConfigError, match="model.timestep: expected at most 0.005 s"):
        ModelParams().replace(timestep=0.01)


def test_errors_in_a_union_name_the_member_or_the_types():
    """A key that takes several types (true/false or a mapping of settings): the error of the mapping's
    member when a mapping is given, else the types the key takes; never pydantic's member tags."""
    from pydantic import Field

    class Settings(schema.Section):
        margin: float = Field(0.01, ge=0)

    class File(schema.Section):
        option: bool | Settings | None = None

    def err(d):
        with pytest.raises(ConfigError) as e:
            schema.validate(File, d, "f.yaml")
        return str(e.value)

    assert err({"option": 5}) == "f.yaml: option: expected true/false or mapping or null, got 5"
    assert err({"option": {"margin": -1}}) == "f.yaml: option.margin: expected a number >= 0, got -1"
    assert err({"option": {"margn": 1}}) == "f.yaml: option.margn: unknown key (expected one of: margin)"
    assert schema.validate(File, {"option": {"margin": 0.02}}, "f.yaml").option.margin == 0.02
