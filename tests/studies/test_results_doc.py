"""docs/results.md: the paper's tables spliced between markers, and the committed ones are current."""
import re
import shutil
from pathlib import Path

import pytest

from bulletnav.errors import UserError
from bulletnav.studies.results_doc import block, splice
from exit_code import cli

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results.md"


def test_splice_replaces_only_the_marked_table():
    doc = f"intro\n\n{block('2', 'old two')}\n\nmiddle\n\n{block('3', 'old three')}\n\nend\n"
    out = splice(doc, {"2": "new two"})
    assert out == doc.replace("old two", "new two")


def test_splice_appends_a_table_without_markers():
    assert splice("intro\n", {"4": "four"}) == f"intro\n\n{block('4', 'four')}\n"
    assert splice("", {"4": "four"}) == f"{block('4', 'four')}\n"


def test_splice_refuses_a_table_marked_twice():
    doc = f"{block('1', 'a')}\n{block('1', 'b')}\n"
    with pytest.raises(UserError, match="table 1 has 2 marked blocks"):
        splice(doc, {"1": "c"}, where="--markdown d.md")


def test_results_doc_holds_every_table_between_markers():
    text = RESULTS.read_text(encoding="utf-8")
    for number in "12345":
        assert len(re.findall(rf"<!-- bulletnav paper --table {number}: begin -->", text)) == 1, number


def test_committed_table2_is_what_paper_markdown_gives(tmp_path, capfd):
    """Table 2 (300 batched point-robot runs, seconds); the full set, Table 1's training
    included (about a minute), is the slow test below."""
    copy = tmp_path / "results.md"
    shutil.copyfile(RESULTS, copy)
    assert cli(["paper", "--table", "2", "--markdown", copy, "--no-progress"]) == 0
    capfd.readouterr()
    assert copy.read_bytes() == RESULTS.read_bytes(), "docs/results.md: rerun `bulletnav paper --markdown`"


@pytest.mark.slow
def test_committed_tables_are_what_paper_markdown_gives(tmp_path, capfd):
    copy = tmp_path / "results.md"
    shutil.copyfile(RESULTS, copy)
    assert cli(["paper", "--markdown", copy, "--no-progress"]) == 0
    capfd.readouterr()
    assert copy.read_bytes() == RESULTS.read_bytes(), "docs/results.md: rerun `bulletnav paper --markdown`"


def test_a_bad_markdown_target_is_refused_before_any_work(tmp_path, capfd):
    assert cli(["paper", "--table", "2", "--markdown", tmp_path, "--no-progress"]) == 2
    err = capfd.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--markdown" in err[0] and "is a folder" in err[0]
