"""paper/DEVIATIONS.md is a set of decision records, and every decision ID the project cites has one.

A record is a ``## D-<area>-<n> Title`` heading and the lines up to the next heading: at most 15
lines (heading included, blank lines after it not counted), with the five fields Paper, Ours, Why,
Key and Evidence. Code, configs, workflow, bench scripts, tests and the two top-level documents
cite records by ID; a cited ID without a record, or an old-style ID (``D3``, ``A6``) left from
before the records, fails with the file:line that cites it.
"""
from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEVIATIONS = ROOT / "paper" / "DEVIATIONS.md"
NOTEBOOK = ROOT / "paper" / "notebook"
MAX_RECORD_LINES = 15
FIELDS = ("Paper", "Ours", "Why", "Key", "Evidence")

AREAS = "sim|agent|analysis|pipeline|tune|walk"
ID = re.compile(rf"\bD-(?:{AREAS})-\d+\b")
HEADING = re.compile(rf"^## (D-(?:{AREAS})-\d+)\b")
# Old-style IDs, only where they point at a decision: "DEVIATIONS D3", "deviation A6", "(A7)".
OLD_ID = re.compile(r"\b(?:DEVIATIONS|[Dd]eviations?)\s+([DA]\d+)\b|\(([DA]\d+)\)")
NOTEBOOK_LINK = re.compile(r"paper/notebook/([\w.-]+\.md)#([\w-]+)")


def _files(patterns: list[str]) -> list[Path]:
    this = Path(__file__).resolve()
    found = {p for pattern in patterns for p in ROOT.glob(pattern) if p.is_file()}
    return sorted(p for p in found if p.resolve() != this)


CITING = ["src/**/*.py", "src/**/*.yaml", "config.yaml", "workflow/**/*.smk", "workflow/**/*.yaml",
          "Snakefile", "README.md", "DEVELOPING.md", "bench/**/*.py", "tests/*.py"]
OLD_STYLE_SCOPE = ["src/**/*.py", "src/**/*.yaml", "config.yaml", "workflow/**/*.yaml", "workflow/**/*.smk"]


def _records() -> dict[str, list[str]]:
    """ID -> the record's lines, heading first, trailing blank lines dropped."""
    records: dict[str, list[str]] = {}
    current: list[str] | None = None
    for line in DEVIATIONS.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            current = None
            match = HEADING.match(line)
            if match:
                assert match.group(1) not in records, f"two records for {match.group(1)}"
                current = records[match.group(1)] = []
        if current is not None:
            current.append(line)
    for lines in records.values():
        while lines and not lines[-1].strip():
            lines.pop()
    return records


def _citations(patterns: list[str], regex: re.Pattern[str]) -> list[tuple[str, str]]:
    """(the ID, "file:line") for every match of ``regex`` in the files of ``patterns``."""
    out = []
    for path in _files(patterns):
        for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            for match in regex.finditer(line):
                cited = next(g for g in match.groups() if g) if match.groups() else match.group(0)
                out.append((cited, f"{path.relative_to(ROOT)}:{number}"))
    return out


def test_every_cited_id_has_a_record():
    records = _records()
    missing = [f"{where}: {cited}" for cited, where in _citations(CITING, ID) if cited not in records]
    assert not missing, ("IDs cited without a record in paper/DEVIATIONS.md:\n  "
                         + "\n  ".join(missing))


def test_no_record_is_longer_than_fifteen_lines():
    long = [f"{rid}: {len(lines)} lines" for rid, lines in _records().items() if len(lines) > MAX_RECORD_LINES]
    assert not long, f"records over {MAX_RECORD_LINES} lines:\n  " + "\n  ".join(long)


def test_every_record_has_the_five_fields():
    incomplete = []
    for rid, lines in _records().items():
        text = "\n".join(lines)
        absent = [field for field in FIELDS if f"**{field}:**" not in text]
        if absent:
            incomplete.append(f"{rid}: no {', '.join(absent)}")
    assert not incomplete, "records without all of Paper/Ours/Why/Key/Evidence:\n  " + "\n  ".join(incomplete)


def test_the_summary_table_lists_every_record():
    text = DEVIATIONS.read_text(encoding="utf-8")
    rows = set(re.findall(rf"^\| (D-(?:{AREAS})-\d+) \|", text, flags=re.MULTILINE))
    records = set(_records())
    assert rows == records, (f"table rows without a record: {sorted(rows - records)}; "
                             f"records without a table row: {sorted(records - rows)}")


def test_notebook_links_point_at_an_entry():
    broken = []
    for number, line in enumerate(DEVIATIONS.read_text(encoding="utf-8").splitlines(), 1):
        for name, anchor in NOTEBOOK_LINK.findall(line):
            page = NOTEBOOK / name
            headings = ({h.lower() for h in re.findall(r"^## (\S+)\s*$", page.read_text(encoding="utf-8"),
                                                       flags=re.MULTILINE)} if page.is_file() else set())
            if anchor not in headings:
                broken.append(f"paper/DEVIATIONS.md:{number}: {name}#{anchor}")
    assert not broken, "notebook links without a '## <ID>' entry:\n  " + "\n  ".join(broken)


def test_no_old_style_ids_in_code_or_config():
    old = [f"{where}: {cited}" for cited, where in _citations(OLD_STYLE_SCOPE, OLD_ID)]
    assert not old, ("old-style decision IDs (cite the D-<area>-<n> record instead):\n  "
                     + "\n  ".join(old))
