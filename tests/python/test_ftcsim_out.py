"""The shared module of the output scripts: readers, number formats, atomic writes and generated blocks."""
import json
import math
import os
import pathlib

import pytest

import ftcsim_out as fo


def test_names_follow_eq_2_and_the_case_directory_layout():
    assert fo.WHEELS == ["front_left", "rear_left", "rear_right", "front_right"]
    assert len(set(fo.PAIRS)) == 6  # C(4, 2) failed pairs
    assert fo.case_dir("out", 7) == "out/cases/000007"
    assert fo.case_dir("out", "123456") == "out/cases/123456"


def test_numbers():
    assert math.isnan(fo.number(""))
    assert math.isnan(fo.number(None))
    assert fo.number("1e-3") == 0.001
    with pytest.raises(ValueError):
        fo.number("abc")
    # shortest round-trips: the text reads back as the same double
    for x in (0.1, 1 / 3, 2.0 ** -1074, 1e300, -0.0):
        assert float(fo.shortest(x)) == x
    assert fo.shortest(0.1) == "0.1"
    assert fo.sig(math.pi) == "3.142"
    assert fo.sig(123456.0, 2) == "1.2e+05"
    assert fo.sig(math.nan) == "" and fo.sig(None) == ""


def test_percentile_is_numpys_linear_default():
    xs = [4.0, 1.0, 3.0, 2.0]  # sorted 1 2 3 4: rank h = 3 p
    assert fo.percentile(xs, 0.0) == 1.0
    assert fo.percentile(xs, 1.0) == 4.0
    assert fo.percentile(xs, 0.5) == 2.5
    assert fo.percentile(xs, 0.95) == pytest.approx(3.85)  # 3 + 0.85 (4 - 3)
    assert fo.percentile([5.0], 0.3) == 5.0


def test_readers_and_writers_round_trip(tmp_path):
    p = str(tmp_path / "t.csv")
    fo.write_csv(p, [["a,b", 1], ['q"uote', 2.5]], header=["name", "value"])
    with open(p, newline="") as f:
        assert f.read() == 'name,value\n"a,b",1\n"q""uote",2.5\n'
    assert fo.read_rows(p) == [{"name": "a,b", "value": "1"}, {"name": 'q"uote', "value": "2.5"}]
    j = str(tmp_path / "runs.jsonl")
    fo.write_text(j, '{"case": 0}\n{"case": 1, "x": [1, 2]}\n')
    assert fo.read_jsonl(j) == [{"case": 0}, {"case": 1, "x": [1, 2]}]
    assert not (tmp_path / "runs.jsonl.tmp").exists()  # written beside, then renamed


def test_replace_block_changes_only_its_block(tmp_path):
    p = tmp_path / "README.md"
    a, b = fo.begin_marker("scripts/a.py"), fo.begin_marker("scripts/b.py")
    p.write_text(f"head\n{a}\nold a\n{fo.END}\nmiddle\n{b}\nold b\n{fo.END}\ntail\n")
    fo.replace_block(str(p), "new b\n", b)
    assert p.read_text() == f"head\n{a}\nold a\n{fo.END}\nmiddle\n{b}\nnew b\n{fo.END}\ntail\n"
    with pytest.raises(SystemExit):
        fo.replace_block(str(p), "x\n", fo.begin_marker("scripts/missing.py"))


def test_a_temporary_is_never_an_existing_file_or_link(tmp_path):
    # A link planted where the old fixed name (report.html.tmp) was: the write never follows it.
    target = tmp_path / "precious.txt"
    target.write_text("mine\n")
    (tmp_path / "report.html.tmp").symlink_to(target)
    fo.write_text(str(tmp_path / "report.html"), "<html></html>\n")
    assert target.read_text() == "mine\n"
    assert (tmp_path / "report.html").read_text() == "<html></html>\n"
    assert not [p for p in tmp_path.iterdir() if ".report.html.tmp." in p.name]


NAMES = ["figures", "report.md", "report.html"]


def no_foreign(path, name):
    return None


def test_an_unmarked_directory_is_refused_and_a_marked_one_replaces_its_set(tmp_path):
    d = tmp_path / "out"
    d.mkdir()
    (d / "notes.txt").write_text("mine\n")
    with pytest.raises(fo.OutputDirError, match="is not empty \\(it holds notes.txt\\) and has no ftcsim marker"):
        fo.OutputDir(str(d), "report", NAMES, no_foreign)
    assert sorted(p.name for p in d.iterdir()) == ["notes.txt"]
    with fo.OutputDir(str(d), "report", NAMES, no_foreign, force=True) as od:
        s = od.fresh_staging()
        (tmp_path / "out" / ".report-partial" / "report.md").write_text("one\n")
        os.makedirs(os.path.join(s, "figures"))
        od.publish(NAMES)
    assert (d / "notes.txt").read_text() == "mine\n"
    assert json.loads((d / ".ftcsim").read_text()) == {"ftcsim_output": "report", "files": ["figures", "report.md"]}
    # The next report has no figures: the old figures/ goes, notes.txt stays.
    with fo.OutputDir(str(d), "report", NAMES, no_foreign) as od:
        (pathlib.Path(od.fresh_staging()) / "report.md").write_text("two\n")
        od.publish(NAMES)
    assert sorted(p.name for p in d.iterdir()) == [".ftcsim", "notes.txt", "report.md"]
    # Another kind's marker, and a marker listing a name outside the kind's, are refused.
    with pytest.raises(fo.OutputDirError, match="holds ftcsim's report output"):
        fo.OutputDir(str(d), "run", ["summary.json"], no_foreign)
    (d / ".ftcsim").write_text('{"ftcsim_output": "report", "files": ["../notes.txt"]}')
    with pytest.raises(fo.OutputDirError, match='files lists "../notes.txt"'):
        fo.OutputDir(str(d), "report", NAMES, no_foreign)
    assert (d / "notes.txt").read_text() == "mine\n"


def test_a_publish_that_fails_at_any_rename_keeps_the_previous_set(tmp_path, monkeypatch):
    d = tmp_path / "out"
    with fo.OutputDir(str(d), "report", NAMES, no_foreign) as od:
        s = pathlib.Path(od.fresh_staging())
        (s / "figures").mkdir()
        (s / "figures" / "a.svg").write_text("<svg/>")
        (s / "report.md").write_text("old\n")
        (s / "report.html").write_text("old\n")
        od.publish(NAMES)

    def tree():
        return sorted((str(p.relative_to(d)), p.read_text() if p.is_file() else "/") for p in d.rglob("*")
                      if ".report-partial" not in str(p))
    before = tree()
    real_rename = os.rename
    for fail_at in range(6):  # 3 entries out, 3 in
        calls = []

        def rename(a, b, fail_at=fail_at, calls=calls):
            calls.append(a)
            if len(calls) == fail_at + 1:
                raise OSError("injected")
            return real_rename(a, b)
        with fo.OutputDir(str(d), "report", NAMES, no_foreign) as od:
            s = pathlib.Path(od.fresh_staging())
            (s / "report.md").write_text("new\n")
            (s / "report.html").write_text("new\n")
            (s / "figures").mkdir()
            monkeypatch.setattr(os, "rename", rename)
            with pytest.raises(OSError, match="the previous result is unchanged"):
                od.publish(NAMES)
            monkeypatch.setattr(os, "rename", real_rename)
        assert tree() == before, fail_at
