"""Bad input to ``jerie pair``: each fault of a real file gets one line on stderr,
``jerie: FILE:LINE: what is wrong`` (or ``jerie: FILE: ...``), exit status 2 and nothing on
stdout; the Python readers raise the project's error with the same message. What a real
file may hold and is accepted (byte-order mark, Windows line endings, blank and comment
lines, unknown columns with a warning) parses to the same numbers.

Most cases run ``jerie.cli.main`` in this process (fast); :func:`test_end_to_end_no_traceback`
runs a few through ``python -m jerie`` to prove the one-line, no-traceback behaviour of the
real command.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from jerie import cli
from jerie.errors import GeometryError, InputError, JerieError, JerieWarning
from jerie.io import read_pair
from jerie.pair import orient_pair
from jerie.synthetic import synthetic_pair

from conftest import run_jerie

HEADER = "point,x_left,y_left,x_right,y_right,gruber"


# --- helpers ------------------------------------------------------------------------------

def jerie(capsys, *args):
    """Run the command line in this process: (exit status, stdout, stderr)."""
    try:
        status = cli.main([str(a) for a in args])
    except SystemExit as exit:             # argparse's own errors
        status = exit.code
    out, err = capsys.readouterr()
    return status, out, err


def numbers(out):
    """The JSON output of ``jerie pair`` without the file's name."""
    result = json.loads(out)
    result.pop("file")
    return result


def bad(capsys, *args, status=2):
    """The one stderr line of a failing run (exit ``status``, nothing on stdout)."""
    code, out, err = jerie(capsys, *args)
    assert code == status, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


def pair_lines(decimals=6):
    """The lines of a good pair file (a synthetic pair, 20 % relief, nine points)."""
    pair = synthetic_pair(seed=21, relief=0.2, extra_points=3)
    frame = pair.frame()
    return pair, frame.to_csv(index=False, float_format=f"%.{decimals}f").splitlines()


@pytest.fixture
def good(tmp_path):
    """(synthetic pair, its file, the file's lines): line 1 the header, points 1..9 on
    lines 2..10 (points 1-6 are those of section 4, gruber 1-6)."""
    pair, lines = pair_lines()
    path = tmp_path / "pair.csv"
    path.write_text("\n".join(lines) + "\n")
    return pair, path, lines


def write(tmp_path, name, text):
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_bytes(text.encode("utf-8"))
    return path


def with_field(lines, line_no, column, value):
    """The lines with the field ``column`` of line ``line_no`` (from 1) replaced."""
    header = lines[0].split(",")
    out = list(lines)
    fields = out[line_no - 1].split(",")
    fields[header.index(column)] = value
    out[line_no - 1] = ",".join(fields)
    return "\n".join(out) + "\n"


def same_message_from_api(path, line, method=None):
    """read_pair raises a JerieError whose message is the command line's after ``jerie: ``."""
    with pytest.raises(JerieError) as error:
        read_pair(path, method=method)
    assert f"jerie: {error.value}" == line
    return error.value


# --- columns ------------------------------------------------------------------------------

def test_misspelled_column(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", "\n".join([lines[0].replace("x_right", "x_rigth")]
                                              + lines[1:]) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:1: missing column 'x_right' (is 'x_rigth' a misspelling?); "
                    f"the header must have point,x_left,y_left,x_right,y_right")
    assert isinstance(same_message_from_api(path, line), InputError)


def test_columns_in_another_case_are_accepted(capsys, tmp_path, good):
    _, path, lines = good
    upper = write(tmp_path, "a.csv", "\n".join([lines[0].replace("point", "Point")
                                                 .replace("x_right", "X_RIGHT")]
                                                + lines[1:]) + "\n")
    same_numbers(read_pair(upper), read_pair(path))
    status, out, err = jerie(capsys, "pair", upper, "--focal", 152, "--json")
    assert (status, err) == (0, "")
    assert numbers(out) == numbers(jerie(capsys, "pair", path, "--focal", 152, "--json")[1])


def test_missing_columns(capsys, tmp_path):
    path = write(tmp_path, "a.csv", "point,x_left,y_left\n1,0,0\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:1: missing columns 'x_right', 'y_right'; the header must "
                    f"have point,x_left,y_left,x_right,y_right")
    same_message_from_api(path, line)


def test_missing_column_after_comment_lines_names_the_header_line(capsys, tmp_path):
    path = write(tmp_path, "a.csv", "# readings of 1957-03-02\n\npoint,x_left,y_left,x_right\n"
                                    "1,0,0,-90\n")
    assert bad(capsys, "pair", path, "--focal", 152) == (
        f"jerie: {path}:3: missing column 'y_right'; the header must have "
        f"point,x_left,y_left,x_right,y_right")


def test_column_twice(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", "\n".join([lines[0] + ",y_left"]
                                              + [l + ",1" for l in lines[1:]]) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:1: column 'y_left' appears twice in the header"
    same_message_from_api(path, line)


def test_semicolon_separated_file(capsys, tmp_path, good):
    _, _, lines = good
    text = "\n".join(l.replace(",", ";").replace(".", ",") for l in lines) + "\n"
    path = write(tmp_path, "excel.csv", text)
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:1: the columns are separated by semicolons; jerie reads "
                    f"comma-separated files (decimal point, not comma) with the header "
                    f"point,x_left,y_left,x_right,y_right")
    same_message_from_api(path, line)


def test_unknown_columns_are_a_warning(capsys, tmp_path, good):
    pair, path, lines = good
    extra = write(tmp_path, "extra.csv", "\n".join(
        [lines[0] + ",operator,,remark"] + [l + ",HGJ,,ok" for l in lines[1:]]) + "\n")
    status, out, err = jerie(capsys, "pair", extra, "--focal", 152, "--json")
    assert status == 0
    assert err.splitlines() == [
        f"jerie: warning: {extra}:1: ignoring unknown columns operator, (unnamed column 8), "
        f"remark (the known ones are point,x_left,y_left,x_right,y_right,gruber)"]
    plain_status, plain, _ = jerie(capsys, "pair", path, "--focal", 152, "--json")
    assert plain_status == 0
    assert numbers(out) == numbers(plain)                # the same numbers
    with pytest.warns(JerieWarning, match="ignoring unknown columns operator"):
        read_pair(extra)


# --- values -------------------------------------------------------------------------------

def test_non_numeric_value(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 4, "y_left", "77.5x"))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:4: column 'y_left' is not a number: '77.5x'"
    same_message_from_api(path, line)


def test_decimal_comma_in_quotes(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 3, "x_left", '"91,83"'))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:3: column 'x_left' is not a number: '91,83' (use a "
                    f"decimal point, not a comma)")


def test_decimal_comma_gives_extra_fields(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 3, "x_left", "91,83"))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:3: 7 field(s), but the header (line 1) has 6: "
                    f"point,x_left,y_left,x_right,y_right,gruber")
    same_message_from_api(path, line)


def test_empty_value(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 5, "y_right", ""))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:5: column 'y_right' is empty"
    same_message_from_api(path, line)


@pytest.mark.parametrize("value", ["nan", "NaN", "inf", "-Infinity", "1e999"])
def test_nan_or_infinity(capsys, tmp_path, good, value):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 6, "x_right", value))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:6: column 'x_right' is {value} (a finite number is needed)"
    same_message_from_api(path, line)


def test_unclosed_quote(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 7, "point", '"6'))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:7: cannot read this CSV line (unexpected end of data)"
    same_message_from_api(path, line)


# --- the file as a whole ------------------------------------------------------------------

@pytest.mark.parametrize("text", ["", "\n\n", "# only a comment\n", "\ufeff"])
def test_empty_file(capsys, tmp_path, text):
    path = write(tmp_path, "empty.csv", text)
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}: the file is empty (expected a header line: "
                    f"point,x_left,y_left,x_right,y_right)")
    same_message_from_api(path, line)


def test_header_only(capsys, tmp_path):
    path = write(tmp_path, "header.csv", HEADER + "\n# no readings yet\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}: the file has a header but no data lines"
    same_message_from_api(path, line)


def test_no_such_file(capsys, tmp_path):
    path = tmp_path / "missing.csv"
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}: cannot read the file (No such file or directory)"
    same_message_from_api(path, line)


def test_not_utf8(capsys, tmp_path, good):
    _, _, lines = good
    text = ("\n".join(lines[:3]) + "\nP\xfcnkt" + lines[3][1:] + "\n").encode("latin-1")
    path = write(tmp_path, "latin1.csv", text)
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:4: the file is not UTF-8 text (save it as UTF-8 CSV)"
    same_message_from_api(path, line)


def test_binary_file(capsys, tmp_path):
    path = write(tmp_path, "photo.csv", b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}: the file is not a CSV text file (it holds NUL bytes)"
    same_message_from_api(path, line)


# --- points -------------------------------------------------------------------------------

def test_duplicated_point(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", "\n".join(lines + [lines[3].replace(",3", ",")]) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:11: point '3' appears twice (first on line 4)"
    same_message_from_api(path, line)


def test_point_without_a_name(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 9, "point", " "))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}:9: the point has no name"
    same_message_from_api(path, line)


@pytest.mark.parametrize("side,other", [("right", "left"), ("left", "right")])
def test_point_in_only_one_picture(capsys, tmp_path, good, side, other):
    _, _, lines = good
    text = with_field(with_field(lines, 8, f"x_{side}", "").splitlines(), 8, f"y_{side}", "")
    path = write(tmp_path, "a.csv", text)
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:8: point '7' is measured on the {other} picture only "
                    f"(x_{side}, y_{side} are empty); every point of a pair must be measured "
                    f"on both pictures")
    same_message_from_api(path, line)


@pytest.mark.parametrize("method,keep,needs", [
    ("general", 4, "at least five"),
    ("flat", 5, "the six points of section 4"),
    ("mountain", 5, "the six points of section 4"),
])
def test_fewer_points_than_the_method_needs(capsys, tmp_path, good, method, keep, needs):
    _, _, lines = good
    path = write(tmp_path, "few.csv", "\n".join(lines[:keep + 1]) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152, "--method", method)
    assert line == f"jerie: {path}: {keep} points; the {method} method needs {needs}"
    same_message_from_api(path, line, method=method)


def test_five_points_are_enough_for_the_general_method(capsys, tmp_path, good):
    pair, _, lines = good
    path = write(tmp_path, "five.csv", "\n".join(lines[:6]) + "\n")
    status, out, err = jerie(capsys, "pair", path, "--focal", 152, "--json")
    assert status == 0, err
    assert json.loads(out)["omega"] == pytest.approx(float(pair.elements.omega), abs=1e-6)


# --- roles (the gruber column) -------------------------------------------------------------

@pytest.mark.parametrize("method", ["flat", "mountain"])
def test_gruber_role_missing(capsys, tmp_path, good, method):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 4, "gruber", ""))
    line = bad(capsys, "pair", path, "--focal", 152, "--method", method)
    assert line == (f"jerie: {path}: gruber role 3 is missing (the flat and mountain methods "
                    f"need points 1 to 6 of section 4, each once)")
    same_message_from_api(path, line, method=method)


def test_gruber_role_repeated(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 9, "gruber", "4"))
    line = bad(capsys, "pair", path, "--focal", 152, "--method", "mountain")
    assert line == f"jerie: {path}:9: gruber role 4 is given twice (first on line 5)"
    same_message_from_api(path, line)


@pytest.mark.parametrize("value", ["7", "0", "two", "2.5"])
def test_gruber_value_not_a_role(capsys, tmp_path, good, value):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 10, "gruber", value))
    line = bad(capsys, "pair", path, "--focal", 152, "--method", "flat")
    assert line == f"jerie: {path}:10: gruber must be 1 to 6 (or empty), not {value!r}"
    same_message_from_api(path, line)


def test_gruber_written_as_float_is_accepted(capsys, tmp_path, good):
    _, path, lines = good
    text = "\n".join([lines[0]] + [l + ".0" if l.rsplit(",", 1)[1] else l
                                   for l in lines[1:]]) + "\n"
    floats = write(tmp_path, "floats.csv", text)
    assert ",1.0\n" in text
    np.testing.assert_array_equal(read_pair(floats).roles, read_pair(path).roles)


def test_incomplete_gruber_column_is_ignored_by_the_general_method(capsys, tmp_path, good):
    pair, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 4, "gruber", ""))
    status, out, err = jerie(capsys, "pair", path, "--focal", 152, "--json")
    assert status == 0, err
    assert json.loads(out)["phi"] == pytest.approx(float(pair.elements.phi), abs=1e-6)


# --- units --------------------------------------------------------------------------------

def scaled(lines, factor):
    header = lines[0].split(",")
    out = [lines[0]]
    for line in lines[1:]:
        fields = line.split(",")
        for i in range(1, 5):
            fields[i] = f"{float(fields[i]) * factor:.9g}"
        out.append(",".join(fields))
    assert header[1:5] == ["x_left", "y_left", "x_right", "y_right"]
    return "\n".join(out) + "\n"


def test_micrometres(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "um.csv", scaled(lines, 1000.0))
    line = bad(capsys, "pair", path, "--focal", 152)
    # the largest value: x_right of point 3 (line 4), -101.447351709 mm
    assert line == (f"jerie: {path}:4: x_right = -101447 lies outside a 230 mm format; the "
                    f"values look like micrometres (picture coordinates must be millimetres)")
    same_message_from_api(path, line)


def test_metres(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "m.csv", scaled(lines, 0.001))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}: all picture coordinates are below 0.23 in size; they look "
                    f"like metres (picture coordinates must be millimetres)")
    same_message_from_api(path, line)


def test_coordinate_outside_the_format(capsys, tmp_path, good):
    _, _, lines = good
    path = write(tmp_path, "a.csv", with_field(lines, 8, "y_left", "472.5"))
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}:8: y_left = 472.5 lies outside a 230 mm format; is it a "
                    f"picture coordinate from the principal point? (picture coordinates must "
                    f"be millimetres)")


def test_all_coordinates_zero(capsys, tmp_path):
    rows = [f"{i},0,0,0,0," for i in range(1, 7)]
    path = write(tmp_path, "zero.csv", "\n".join([HEADER] + rows) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == f"jerie: {path}: all picture coordinates are zero"


# --- the principal distance and the other options ------------------------------------------

@pytest.mark.parametrize("focal,message", [
    ("0", "--focal 0: the principal distance must be a positive number of mm"),
    ("-152", "--focal -152: the principal distance must be a positive number of mm"),
    ("nan", "--focal nan: the principal distance must be a positive number of mm"),
    ("inf", "--focal inf: the principal distance must be a positive number of mm"),
    ("0.152", "--focal 0.152: an absurd principal distance for an aerial camera; it looks "
              "like metres (expected millimetres, 20 to 2000)"),
    ("152000", "--focal 152000: an absurd principal distance for an aerial camera; it looks "
               "like micrometres (expected millimetres, 20 to 2000)"),
    ("5000", "--focal 5000: an absurd principal distance for an aerial camera (expected "
             "millimetres, 20 to 2000)"),
])
def test_bad_focal_length(capsys, good, focal, message):
    _, path, _ = good
    assert bad(capsys, "pair", path, "--focal", focal) == f"jerie: {message}"


def test_focal_not_a_number(capsys, good):
    _, path, _ = good
    assert bad(capsys, "pair", path, "--focal", "152mm") == (
        "jerie: --focal 152mm: the principal distance must be a number of mm")


def test_orient_pair_refuses_a_non_positive_focal_length(good):
    pair, _, _ = good
    with pytest.raises(InputError, match="the principal distance must be a positive number"):
        orient_pair(pair.x, pair.y, pair.x_star, pair.y_star, -152.0)


@pytest.mark.parametrize("option,value,message", [
    ("--tolerance", "0", "--tolerance 0: must be a positive number of mm"),
    ("--tolerance", "nan", "--tolerance nan: must be a positive number of mm"),
    ("--max-iterations", "0", "--max-iterations 0: must be at least 1"),
    ("--tolerance", "inf", "--tolerance inf: must be a positive number of mm"),
    ("--bx", "nan", "--bx nan: the base component must be a finite number, not zero"),
    ("--bx", "0", "--bx 0: the base component must be a finite number, not zero"),
])
def test_bad_options(capsys, good, option, value, message):
    _, path, _ = good
    assert bad(capsys, "pair", path, "--focal", 152, option, value, "--json") == (
        f"jerie: {message}")


# --- degenerate geometry ------------------------------------------------------------------

def write_frame(tmp_path, name, frame):
    path = tmp_path / name
    frame.to_csv(path, index=False, float_format="%.9f")
    return path


def test_all_points_on_one_line(capsys, tmp_path):
    t = np.linspace(-60.0, 100.0, 8)
    rows = [f"{i + 1},{u:.6f},{0.5 * u + 3:.6f},{u - 90:.6f},{0.5 * u + 4:.6f},"
            for i, u in enumerate(t)]
    path = write(tmp_path, "line.csv", "\n".join([HEADER] + rows) + "\n")
    line = bad(capsys, "pair", path, "--focal", 152)
    assert line == (f"jerie: {path}: all 8 points lie on one straight line in the left "
                    f"picture; the five elements need points spread over the overlap")
    with pytest.raises(GeometryError, match="all 8 points lie on one straight line"):
        data = read_pair(path)
        orient_pair(data.x, data.y, data.x_star, data.y_star, 152.0)


def test_same_picture_twice(capsys, tmp_path, good):
    pair, _, _ = good
    frame = pair.frame()
    frame["x_right"], frame["y_right"] = frame["x_left"], frame["y_left"]
    path = write_frame(tmp_path, "twice.csv", frame)
    assert bad(capsys, "pair", path, "--focal", 152) == (
        f"jerie: {path}: every point has the same x on both pictures (zero bases x - x*): "
        f"the two pictures are not a stereo pair")


@pytest.mark.parametrize("method", ["flat", "mountain"])
def test_zero_base_of_a_point(capsys, tmp_path, good, method):
    pair, _, _ = good
    frame = pair.frame()
    frame.loc[3, "x_right"] = frame.loc[3, "x_left"]           # point 4: x - x* = 0
    path = write_frame(tmp_path, "zero_b.csv", frame)
    line = bad(capsys, "pair", path, "--focal", 152, "--method", method)
    assert line == (f"jerie: {path}:5: point '4' (point 4 of section 4) has a zero base x - x* "
                    f"(the same abscissa on both pictures: a point at infinite distance, or "
                    f"not the same point); (15) and (18) divide by the bases")


@pytest.mark.parametrize("method", ["flat", "mountain"])
def test_d_equal_to_zero(capsys, tmp_path, good, method):
    pair, _, _ = good
    frame = pair.frame()
    frame[["y_left", "y_right"]] = 0.0                  # every point on the x axis
    path = write_frame(tmp_path, "d0.csv", frame)
    line = bad(capsys, "pair", path, "--focal", 152, "--method", method)
    assert line == (f"jerie: {path}: d, the mean |y| of points 3 to 6 of section 4, is zero: "
                    f"they must lie off the x axis, at y = +d and -d ((15) and (18) divide by d)")


def test_d_equal_to_zero_without_roles(capsys, tmp_path, good):
    pair, _, _ = good
    frame = pair.frame().drop(columns="gruber")
    frame[["y_left", "y_right"]] = 0.0
    path = write_frame(tmp_path, "d0.csv", frame)
    line = bad(capsys, "pair", path, "--focal", 152, "--method", "mountain")
    assert line == (f"jerie: {path}: every point lies on the x axis (y = 0) of the left "
                    f"picture; points 3 to 6 of section 4 must lie at y = +d and -d")


# --- accepted as they come -----------------------------------------------------------------

def same_numbers(a, b):
    assert a.points == b.points
    for name in ("x", "y", "x_star", "y_star"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.roles, b.roles)


@pytest.mark.parametrize("variant", ["bom", "crlf", "cr", "blank-and-comments", "spaces",
                                     "trailing-commas", "all-at-once"])
def test_accepted_file_variants_parse_to_the_same_numbers(capsys, tmp_path, good, variant):
    pair, path, lines = good
    body = list(lines)
    if variant in ("blank-and-comments", "all-at-once"):
        body = (["# Stereocomparator readings, model 1-2", ""] + body[:4] + ["", "   ",
                "# the points of section 4 continue"] + body[4:] + [""])
    if variant in ("spaces", "all-at-once"):
        body = [", ".join(l.split(",")) + "  " if not l.startswith("#") else l for l in body]
    if variant == "trailing-commas":
        body = [l + ",," for l in body]
    end = {"crlf": "\r\n", "cr": "\r", "all-at-once": "\r\n"}.get(variant, "\n")
    text = end.join(body) + end
    if variant in ("bom", "all-at-once"):
        text = "\ufeff" + text
    other = write(tmp_path, f"{variant}.csv", text)
    same_numbers(read_pair(other), read_pair(path))
    status, out, err = jerie(capsys, "pair", other, "--focal", 152, "--json")
    assert status == 0 and err == ""
    assert numbers(out) == numbers(jerie(capsys, "pair", path, "--focal", 152, "--json")[1])


# --- no convergence -----------------------------------------------------------------------

@pytest.fixture
def steep(tmp_path):
    """A pair over steep terrain (30 % relief) that the flat method approaches slowly."""
    pair = synthetic_pair(seed=5, relief=0.3)
    path = tmp_path / "steep.csv"
    pair.write_csv(path, decimals=9)
    return path


def test_no_convergence_exit_3_with_the_last_parallaxes(capsys, steep):
    status, out, err = jerie(capsys, "pair", steep, "--focal", 152, "--method", "flat",
                             "--max-iterations", 3, "--tolerance", "1e-12", "--json")
    assert status == 3
    result = json.loads(out)
    assert result["converged"] is False and result["iterations"] == 3
    history = result["history"]
    assert [h["iteration"] for h in history] == [0, 1, 2, 3]
    assert {"omega", "phi", "kappa", "by_bx", "bz_bx", "max_abs_p"} <= set(history[0])
    last = ", ".join(f"{h['max_abs_p']:.3g}" for h in history[-3:])
    assert err.splitlines() == [f"jerie: {steep}: the approximation did not converge in 3 "
                                f"iterations; largest |p| (mm) in the last iterations: {last}"]


def test_no_convergence_text_output(capsys, steep):
    status, out, err = jerie(capsys, "pair", steep, "--focal", 152, "--method", "flat",
                             "--max-iterations", 2, "--tolerance", "1e-12")
    assert status == 3
    assert "NOT converged after 2 approximations" in out
    assert len(err.splitlines()) == 1 and "did not converge in 2 iterations" in err


def test_run_away_approximation_is_reported_not_a_wrong_answer(capsys, tmp_path):
    # elements far outside the small-angle series: the flat method runs away
    pair = synthetic_pair(seed=0, relief=0.3, elements=(0.4, 0.4, 0.4, 0.0, 0.0))
    path = tmp_path / "wild.csv"
    pair.frame().to_csv(path, index=False, float_format="%.9f")
    status, out, err = jerie(capsys, "pair", path, "--focal", 152, "--method", "flat",
                             "--json")
    assert status == 3
    result = json.loads(out)                       # strict JSON: no NaN
    assert result["converged"] is False
    lines = err.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"jerie: {path}: the approximation ran away (diverged) in ")
    assert "largest |p| (mm) in the last iterations: " in lines[0]


# --- the real command: one line, never a traceback -------------------------------------------

def test_end_to_end_no_traceback(tmp_path, good, steep):
    pair, path, lines = good
    broken = write(tmp_path, "broken.csv", with_field(lines, 4, "y_left", "abc"))
    done = run_jerie("pair", broken, "--focal", 152)
    assert (done.returncode, done.stdout) == (2, "")
    assert done.stderr == f"jerie: {broken}:4: column 'y_left' is not a number: 'abc'\n"
    frame = pair.frame()
    frame.loc[0, "x_right"] = frame.loc[0, "x_left"]
    zero = write_frame(tmp_path, "zero.csv", frame)
    done = run_jerie("pair", zero, "--focal", 152, "--method", "flat")
    assert (done.returncode, done.stdout) == (2, "")
    assert done.stderr.startswith(f"jerie: {zero}:2: point '1' (point 1 of section 4) has a "
                                  f"zero base")
    assert len(done.stderr.splitlines()) == 1          # no numpy warnings either
    done = run_jerie("pair", steep, "--focal", 152, "--method", "flat", "--max-iterations", 2,
                     "--tolerance", "1e-12", "--json")
    assert done.returncode == 3 and json.loads(done.stdout)["converged"] is False
    assert len(done.stderr.splitlines()) == 1 and "Traceback" not in done.stderr


def test_internal_error_is_one_line_too(capsys, monkeypatch, good):
    _, path, _ = good

    def broken(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr("jerie.commands.pair.orient_pair", broken)
    monkeypatch.delenv("JERIE_TRACEBACK", raising=False)
    assert bad(capsys, "pair", path, "--focal", 152, status=1) == (
        "jerie: internal error (ZeroDivisionError: float division by zero); please report it "
        "with the input files (JERIE_TRACEBACK=1 shows the traceback)")
