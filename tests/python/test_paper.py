"""paper.py's classification of the published cells: half a printed unit, the match rules, the cell classes."""
import math

import pytest

import paper


def test_half_unit_of_the_last_printed_digit():
    assert paper.half_unit("0.006") == pytest.approx(0.0005)
    assert paper.half_unit("0.25") == pytest.approx(0.005)
    assert paper.half_unit("12") == 0.5


def test_compare_cell_matches_within_half_a_printed_unit():
    # 0.0063 printed as "0.006": 0.0064 is 0.0001 away, inside half a unit (0.0005); 0.0070 is not.
    c = paper.compare_cell(0.006, "0.006", 0.0064)
    assert c["match_print"] and c["half_unit"] == pytest.approx(0.0005)
    assert c["log_ratio"] == pytest.approx(math.log(0.0064 / 0.006))
    assert not paper.compare_cell(0.006, "0.006", 0.0070)["match_print"]
    # opposite signs have no log ratio
    assert paper.compare_cell(0.5, "0.5", -0.5)["log_ratio"] is None


def test_every_published_cell_has_exactly_one_class():
    for t in (1, 2, 3, 4):
        for (row, col) in paper.published(t):
            cls, why = paper.cell_class(t, row, col)
            assert cls in paper.CLASSES and why
    with pytest.raises(ValueError):
        paper.cell_class(5, "no such row", "no such column")


def test_coincidences_group_identical_printed_rows():
    pub = {("a", "X_e_RMS"): (1.0, "1.0"), ("a", "Y_e_RMS"): (2.0, "2.0"),
           ("b", "X_e_RMS"): (1.0, "1.0"), ("b", "Y_e_RMS"): (2.0, "2.0"),
           ("c", "X_e_RMS"): (1.0, "1.0"), ("c", "Y_e_RMS"): (3.0, "3.0")}
    assert paper.coincidences(pub) == [(("1.0", "2.0"), ["a", "b"])]
