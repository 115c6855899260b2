"""docs/robustness.md's table of limits states the values of include/ftcsim/core/constants.hpp."""
import os
import re

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def constants():
    """name -> value of every `inline constexpr ... kName = EXPR;` whose EXPR is a number or a product or shift."""
    with open(os.path.join(ROOT, "include", "ftcsim", "core", "constants.hpp"), encoding="utf-8") as f:
        text = f.read()
    out = {}
    for name, expr in re.findall(r"inline constexpr [\w:]+ (k\w+) = ([^;]+);", text):
        e = re.sub(r"std::\w+\{(\d+)\}", r"\1", expr).replace("'", "")
        e = re.sub(r"(\d)u\b", r"\1", e)
        if re.fullmatch(r"[\d.e+\-*<() ]+", e):
            out[name] = eval(e)  # noqa: S307 - digits and operators only
    return out


def table():
    """constant -> the number of its value column in docs/robustness.md's Limits table."""
    with open(os.path.join(ROOT, "docs", "robustness.md"), encoding="utf-8") as f:
        text = f.read()
    section = text.split("## Limits", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 4 and cells[1].startswith("`k"):
            rows[cells[1].strip("`")] = float(cells[2].split()[0])
    return rows


def test_every_limit_in_the_table_is_the_constant():
    c, t = constants(), table()
    assert len(t) >= 12
    for name, value in t.items():
        assert name in c, f"{name} is not in constants.hpp"
        assert c[name] == value, f"{name}: docs say {value}, constants.hpp {c[name]}"


def test_the_parser_reads_the_forms_constants_hpp_uses():
    c = constants()
    assert c["kMaxInputFileBytes"] == 4 * 1024 * 1024
    assert c["kOutputBufferBytes"] == 1 << 20
    assert c["kMaxSteps"] == 10 ** 9
