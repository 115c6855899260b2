"""The shared module of the output scripts: readers, number formats, atomic writes and generated blocks."""
import math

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
