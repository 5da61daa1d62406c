"""``python -m jerie sheet``: the worked example, a pair file, --desk, --csv, --xlsx,
--counts, exit statuses and bad input."""

import pandas as pd
import pytest
from openpyxl import load_workbook

from jerie.hand.example import worked_pair

from conftest import run_jerie


@pytest.fixture(scope="module")
def pair_file(tmp_path_factory):
    pair = worked_pair()
    path = tmp_path_factory.mktemp("sheet") / "pair.csv"
    pair.write_csv(path, decimals=3)
    return pair, path


def test_worked_example_prints_every_form_and_the_comparison():
    done = run_jerie("sheet")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert out.startswith("Worked example: a three-photograph strip over mountainous terrain")
    for text in ("Form 1. Readings", "Model 1 (101-102): Approximation 1",
                 "Model 2 (102-103): Scale transfer (19)", "Strip coordinates (section 11)",
                 "Desk calculator beside float64", "every difference within its bound: yes"):
        assert text in out, text
    assert "\u00b0" in out                      # sexagesimal angles on the desk forms


def test_pair_file_in_float64_and_desk(pair_file):
    pair, path = pair_file
    done = run_jerie("sheet", path, "--focal", pair.f)
    assert done.returncode == 0, done.stderr
    assert "float64 arithmetic" in done.stdout and "Reduction 1, (8), (9)" in done.stdout
    assert "beside float64" not in done.stdout
    desk = run_jerie("sheet", path, "--focal", pair.f, "--desk", "--angles", "centesimal")
    assert desk.returncode == 0, desk.stderr
    assert "desk calculator arithmetic" in desk.stdout
    assert "every difference within its bound: yes" in desk.stdout
    assert "g\n" in desk.stdout or "g " in desk.stdout          # centesimal angles


def test_csv_and_xlsx_written(pair_file, tmp_path):
    pair, path = pair_file
    out = tmp_path / "forms"
    book = tmp_path / "pair.xlsx"
    done = run_jerie("sheet", path, "--focal", pair.f, "--desk", "--csv", out, "--xlsx", book)
    assert done.returncode == 0, done.stderr
    files = sorted(p.name for p in out.iterdir())
    assert files[:2] == ["01_Readings.csv", "01_Readings_constants.csv"]
    assert "02_Parallaxes_0.csv" in files
    assert any(f.endswith("_Reduction_1.csv") for f in files)
    readings = pd.read_csv(out / "01_Readings.csv", dtype=str)
    assert list(readings.columns) == ["point", "role", "x", "y", "x*", "y*"]
    assert len(readings) == len(pair.points)
    wb = load_workbook(book)
    assert wb.sheetnames[0] == "Readings" and wb.sheetnames[-2:] == ["Result", "Tables"]
    assert [c.value for c in wb["Result"][1]] == ["model", "omega", "phi", "kappa", "by/bx",
                                                  "bz/bx"]
    assert str(wb["Result"]["B2"].value).startswith("=")
    assert "Tables" in wb.sheetnames            # --desk: the desk spreadsheet


def test_worked_example_workbook(tmp_path):
    """--focal equal to the example's f is accepted (the synopsis shows --focal F)."""
    book = tmp_path / "strip.xlsx"
    done = run_jerie("sheet", "--focal", "152", "--xlsx", book, "--counts")
    assert done.returncode == 0, done.stderr
    wb = load_workbook(book)
    assert "Photos" in wb.sheetnames and "M2 Transfer" in wb.sheetnames


def test_counts_table(pair_file):
    pair, path = pair_file
    done = run_jerie("sheet", path, "--focal", pair.f, "--counts")
    assert done.returncode == 0, done.stderr
    out = done.stdout
    for text in ("Operation counts", "multiplications", "divisions", "additions", "look-ups",
                 "(8) kappa", "(13) y(1)", "(18)", "Hours of computing for the model",
                 "Section 7 in numbers", "flat (15)", "mountain (18)"):
        assert text in out, text
    assert "Form 1." not in out


@pytest.mark.parametrize("args, message", [
    (["--focal", "150"], "--focal 150: the built-in example has f = 152 mm; another "
                         "principal distance applies to FILE.csv"),
    (["{file}"], "--focal F (the principal distance in mm) is needed"),
    (["{file}", "--focal", "0.152"], "absurd principal distance"),
    (["{file}", "--focal", "152", "--tolerance", "-1"], "--tolerance -1"),
    (["{missing}", "--focal", "152"], "cannot read the file"),
])
def test_bad_input_exits_2_with_one_line(pair_file, tmp_path, args, message):
    _, path = pair_file
    args = [a.format(file=path, missing=tmp_path / "none.csv") for a in args]
    done = run_jerie("sheet", *args)
    assert done.returncode == 2
    assert done.stdout == ""
    assert done.stderr.startswith("jerie: ") and message in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_malformed_file_names_the_line(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("point,x_left,y_left,x_right,y_right\n1,0,0,-90,1\n2,1,x,0,0\n")
    done = run_jerie("sheet", path, "--focal", 152)
    assert done.returncode == 2
    assert done.stderr.strip() == f"jerie: {path}:3: column 'y_left' is not a number: 'x'"


def test_no_convergence_exits_3(pair_file):
    pair, path = pair_file
    done = run_jerie("sheet", path, "--focal", pair.f, "--max-iterations", "1",
                     "--tolerance", "1e-9")
    assert done.returncode == 3
    assert "did not converge" in done.stderr
    assert "Form 1. Readings" in done.stdout


def test_the_worked_example_is_jerie_sheet():
    """The superseded ``jerie example`` is gone: ``jerie sheet`` is the worked example."""
    from jerie.cli import COMMANDS

    assert "example" not in COMMANDS and "sheet" in COMMANDS
    done = run_jerie("example")
    assert done.returncode == 2 and "invalid choice: 'example'" in done.stderr
