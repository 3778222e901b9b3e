"""The one reader of tools/floorplans.py's manifest.csv (splits and the ranking report)."""
import pytest

from coexplore.evaluation.floorplan_manifest import read_manifest_rows


class ManifestProblem(Exception):
    pass


def test_rows_come_back_as_dicts_and_missing_columns_name_the_file(tmp_path):
    path = tmp_path / "manifest.csv"
    path.write_text("name,status,source_id\nplan_a,ok,b1\nplan_b,excluded,b2\n")
    rows = read_manifest_rows(path, ("name", "status"))
    assert [r["name"] for r in rows] == ["plan_a", "plan_b"] and rows[1]["status"] == "excluded"
    with pytest.raises(ManifestProblem, match=r"manifest.csv: .*needs the columns name, png_sha256"):
        read_manifest_rows(path, ("name", "png_sha256"), ManifestProblem)


def test_an_empty_manifest_is_refused_unless_allowed(tmp_path):
    path = tmp_path / "empty.csv"
    path.write_text("name,status\n")
    with pytest.raises(ValueError, match="empty.csv"):
        read_manifest_rows(path, ("name",))
    assert read_manifest_rows(path, ("name",), allow_empty=True) == []


def test_unreadable_and_binary_files_give_the_callers_error(tmp_path):
    with pytest.raises(ManifestProblem, match="missing.csv: cannot read"):
        read_manifest_rows(tmp_path / "missing.csv", ("name",), ManifestProblem)
    binary = tmp_path / "binary.csv"
    binary.write_bytes(b"\xff\xfe\x00name\n\x80\x81")
    with pytest.raises(ManifestProblem, match="binary.csv"):
        read_manifest_rows(binary, ("name",), ManifestProblem)
