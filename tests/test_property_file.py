"""Property files: the shipped tyre in both forms, [UNITS] conversion, and errors on bad files."""
from pathlib import Path

import pytest

from tyres import load_tyre, TyreFileError

DATA = Path(__file__).resolve().parents[1] / "tyres" / "data"

TIR_TEMPLATE = """[MDI_HEADER]
FILE_TYPE = 'tir'
(COMMENTS)
{{comment_string}}
'free text = with an equals sign'
[UNITS]
LENGTH = '{length}'
FORCE = '{force}'
ANGLE = '{angle}'
MASS = 'kg'
TIME = 'second'
[MODEL]
PROPERTY_FILE_FORMAT = '{fmt}'   $ trailing comment
[DIMENSION]
UNLOADED_RADIUS = {radius}
WIDTH = 205
[PARAMETER]
VERTICAL_STIFFNESS = {kz}  ! per length unit
VERTICAL_DAMPING = 0.5
ROLLING_RESISTANCE = 3.0
CSLIP = 95000
CALPHA = {calpha}
UMIN = {umin}
UMAX = 1.0
RELAX_LENGTH_X = 150
RELAX_LENGTH_Y = 450
"""


def write_tir(tmp_path, **overrides):
    values = dict(length="mm", force="newton", angle="radian", fmt="FIALA", radius="316.0",
                  kz="220.0", calpha="70000", umin="0.85")
    values.update(overrides)
    path = tmp_path / "t.tir"
    path.write_text(TIR_TEMPLATE.format(**values))
    return path


def test_shipped_tir_in_mm_reads_as_si():
    t = load_tyre(DATA / "sedan_205_55R16.tir")
    assert t.unloaded_radius == pytest.approx(0.316)
    assert t.width == pytest.approx(0.205)
    assert t.vertical_stiffness == pytest.approx(220e3)    # 220 N/mm
    assert t.vertical_damping == pytest.approx(500.0)      # 0.5 N s/mm
    assert t.rolling_resistance == pytest.approx(0.003)
    assert t.relaxation_length_y == pytest.approx(0.45)
    assert t.calpha == pytest.approx(70000.0)


def test_yaml_and_tir_forms_agree():
    a = load_tyre(DATA / "sedan_205_55R16.tir").as_dict()
    b = load_tyre(DATA / "sedan_205_55R16.yaml").as_dict()
    assert a.keys() == b.keys()
    for key in a:
        assert a[key] == pytest.approx(b[key]), key


def test_units_section_honoured(tmp_path):
    # Metres, kilonewtons and degrees: CALPHA 1.2 kN/deg = 1200 * 180 / pi N/rad.
    t = load_tyre(write_tir(tmp_path, length="meter", force="kN", angle="degree",
                            radius="0.316", kz="220", calpha="1.2"))
    assert t.unloaded_radius == pytest.approx(0.316)
    assert t.vertical_stiffness == pytest.approx(220e3)
    assert t.calpha == pytest.approx(1200.0 * 180.0 / 3.141592653589793)
    assert t.cslip == pytest.approx(95e6)     # 95000 kN per unit slip
    assert t.width == pytest.approx(205.0)    # 205 m: the file said metres


@pytest.mark.parametrize("overrides,needle", [
    (dict(fmt="PAC2002"), "PROPERTY_FILE_FORMAT"),
    (dict(kz="stiff"), "VERTICAL_STIFFNESS: expected a number"),
    (dict(kz="-220"), "VERTICAL_STIFFNESS: expected a positive number"),
    (dict(umin="1.1"), "UMIN: expected UMIN <= UMAX"),
    (dict(length="furlong"), "LENGTH: expected one of"),
])
def test_malformed_tir_names_file_and_key(tmp_path, overrides, needle):
    path = write_tir(tmp_path, **overrides)
    with pytest.raises(TyreFileError) as err:
        load_tyre(path)
    assert str(path) in str(err.value)
    assert needle in str(err.value)


def test_missing_parameter(tmp_path):
    path = write_tir(tmp_path)
    path.write_text(path.read_text().replace("CSLIP = 95000\n", ""))
    with pytest.raises(TyreFileError, match="CSLIP: missing"):
        load_tyre(path)


def test_yaml_errors(tmp_path):
    path = tmp_path / "t.yaml"
    path.write_text("property_file_format: FIALA\nunloaded_radius: 0.3\ncslipp: 1\n")
    with pytest.raises(TyreFileError, match="cslipp: unknown key"):
        load_tyre(path)
    path.write_text("property_file_format: FIALA\nunloaded_radius: big\n")
    with pytest.raises(TyreFileError, match="unloaded_radius: expected a number"):
        load_tyre(path)
    with pytest.raises(TyreFileError, match="cannot read"):
        load_tyre(tmp_path / "absent.tir")


# --------------------------------------------------------------------------- combined slip
# COMBINED_SLIP (project extension, [MODEL]; combined_slip in YAML): 'ELLIPSE' default, 'NONE'.

def with_combined_slip(path, value):
    text = path.read_text().replace("[DIMENSION]\n", f"COMBINED_SLIP = {value}\n[DIMENSION]\n")
    path.write_text(text)
    return path


def test_shipped_tyre_limits_the_resultant():
    assert load_tyre(DATA / "sedan_205_55R16.tir").combined_slip == "ELLIPSE"
    assert load_tyre(DATA / "sedan_205_55R16.yaml").combined_slip == "ELLIPSE"


@pytest.mark.parametrize("value,expected", [("'NONE'", "NONE"), ("'ELLIPSE'", "ELLIPSE"),
                                            ("'none'", "NONE"), ("ellipse  $ comment", "ELLIPSE")])
def test_combined_slip_read_from_tir(tmp_path, value, expected):
    assert load_tyre(with_combined_slip(write_tir(tmp_path), value)).combined_slip == expected


def test_combined_slip_defaults_to_ellipse(tmp_path):
    assert load_tyre(write_tir(tmp_path)).combined_slip == "ELLIPSE"
    path = tmp_path / "t.yaml"
    path.write_text((DATA / "sedan_205_55R16.yaml").read_text().replace("combined_slip: ELLIPSE", ""))
    assert load_tyre(path).combined_slip == "ELLIPSE"


@pytest.mark.parametrize("value,expected", [("NONE", "NONE"), ("none", "NONE"), ("Ellipse", "ELLIPSE")])
def test_combined_slip_read_from_yaml(tmp_path, value, expected):
    path = tmp_path / "t.yaml"
    path.write_text((DATA / "sedan_205_55R16.yaml").read_text()
                    .replace("combined_slip: ELLIPSE", f"combined_slip: {value}"))
    assert load_tyre(path).combined_slip == expected


def test_bad_combined_slip_in_tir_names_file_key_and_choices(tmp_path):
    path = with_combined_slip(write_tir(tmp_path), "'CIRCLE'")
    with pytest.raises(TyreFileError) as err:
        load_tyre(path)
    message = str(err.value)
    assert message == (f"{path}: COMBINED_SLIP: expected one of 'ELLIPSE', 'NONE', got 'CIRCLE'")
    assert "\n" not in message


@pytest.mark.parametrize("value,shown", [("circle", "'CIRCLE'"), ("off", "False"), ("1", "1")])
def test_bad_combined_slip_in_yaml_names_file_key_and_choices(tmp_path, value, shown):
    path = tmp_path / "t.yaml"
    path.write_text((DATA / "sedan_205_55R16.yaml").read_text()
                    .replace("combined_slip: ELLIPSE", f"combined_slip: {value}"))
    with pytest.raises(TyreFileError) as err:
        load_tyre(path)
    message = str(err.value)
    assert message == f"{path}: COMBINED_SLIP: expected one of 'ELLIPSE', 'NONE', got {shown}"
    assert "\n" not in message
