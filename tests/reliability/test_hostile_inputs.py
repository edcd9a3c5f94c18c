"""Issue 25 ("Hostile round two"): inputs that crashed or were silently wrong.

One section per class of the issue; each test pins the class, not just its
example. The contract for bad input: exit 2, exactly one line on stderr naming
the file and key or option, no traceback, nothing written; the Gym API raises
a ValueError that names the argument.
"""
import csv
import io
import subprocess
from pathlib import Path

import pytest
from reliability_helpers import BULLETNAV, cli, one_error_line

from bulletnav.core.world.suite_csv import MAX_FIELD, read_suite
from bulletnav.errors import UserError
from bulletnav.resources import worlds_dir

TIMEOUT = 60  # [s] a subprocess that takes longer has hung


def bad(argv, capfd, mention=None) -> str:
    """`bulletnav argv` in-process: exit 2, one line naming `mention`."""
    code = cli(argv)
    _, err = capfd.readouterr()
    line = one_error_line(err)
    assert code == 2, (argv, code, err)
    assert mention is None or mention in line, line
    return line


def bad_process(argv, mention=None) -> str:
    """The same in a fresh process: PyBullet's banner would be a second line."""
    proc = subprocess.run([BULLETNAV, *map(str, argv)], capture_output=True, text=True, timeout=TIMEOUT)
    line = one_error_line(proc.stderr)
    assert proc.returncode == 2, (argv, proc.returncode, proc.stderr)
    assert mention is None or mention in line, line
    return line


# ---- suite.csv: every column checked up front -------------------------------------------

SUITE = worlds_dir() / "suite"


def _suite(tmp_path, column: str, value: str) -> Path:
    """The shipped suite's folder with `column` of its first row set to `value`."""
    rows = list(csv.DictReader(io.StringIO((SUITE / "suite.csv").read_text())))
    rows[0][column] = value
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    (tmp_path / "suite.csv").write_text(out.getvalue())
    return tmp_path


@pytest.mark.parametrize(("column", "value"), [
    ("shortest_path_m", "0"), ("shortest_path_m", "-3"), ("difficulty", "5.0"), ("difficulty", "1e300"),
    ("difficulty", "nan"), ("tier", "7"), ("tier", "0"), ("tier", "1.5"), ("family", "hexagons"),
    ("task", "-1"), ("task", "x"), ("tortuosity", "0.5"), ("dispersion", "17"), ("closest", "-1"),
    ("file", "../../etc/passwd.toml"), ("file", "/abs/w.toml"), ("file", "w.txt"), ("world", " "),
    ("world", "w" * (MAX_FIELD + 1)),
])
def test_every_suite_csv_column_is_bounded(tmp_path, column, value):
    with pytest.raises(UserError) as err:
        read_suite(_suite(tmp_path, column, value))
    message = str(err.value)
    assert message.startswith(f"{tmp_path / 'suite.csv'}: line 2") and "\n" not in message, message
    assert f"column {column}" in message or "not CSV" in message, message


def test_a_field_over_the_csv_limit_is_one_line_naming_the_line(tmp_path, capfd):
    folder = _suite(tmp_path, "world", "w" * (128 * 1024 + 1))
    line = bad(["eval", "--suite", folder, "--navigator", "teacher", "--robot", "point", "--sonar",
                "ideal", "--no-progress"], capfd, mention="suite.csv: line 2")
    assert f"at most {MAX_FIELD} characters" in line, line


def test_a_suite_task_listed_twice_is_refused(tmp_path):
    rows = (SUITE / "suite.csv").read_text().splitlines()
    (tmp_path / "suite.csv").write_text("\n".join([*rows[:2], rows[1]]) + "\n")
    with pytest.raises(UserError, match="line 3: world 'suite-scattered-t1-0' task 0 is listed twice"):
        read_suite(tmp_path)


def test_a_short_suite_row_is_refused(tmp_path):
    rows = (SUITE / "suite.csv").read_text().splitlines()
    (tmp_path / "suite.csv").write_text("\n".join([rows[0], rows[1].rsplit(",", 1)[0]]) + "\n")
    with pytest.raises(UserError, match="line 2: expected 12 fields"):
        read_suite(tmp_path)


def test_the_shipped_suite_reads_whole():
    assert len(read_suite(SUITE)) == len((SUITE / "suite.csv").read_text().splitlines()) - 1
