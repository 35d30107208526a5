"""docs/model.md §17 and the code: every reading names the file that takes it, and each file named
says which reading it takes (its docstring names docs/model.md §17)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "docs" / "model.md"
ITEM = re.compile(r"^(\d+)\. \*\*", re.MULTILINE)
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


def readings() -> dict[int, str]:
    """The numbered items of §17, number -> text."""
    text = MODEL.read_text()
    section = text[text.index("## 17. Readings") :]
    if (end := section.find("\n## ", 1)) > 0:
        section = section[:end]
    starts = list(ITEM.finditer(section))
    return {
        int(m.group(1)): section[m.start() : (starts[k + 1].start() if k + 1 < len(starts) else len(section))]
        for k, m in enumerate(starts)
    }


def code_files(item: str) -> list[Path]:
    """The files under src/ or workflow/ that an item links to."""
    paths = [(MODEL.parent / target).resolve() for target in LINK.findall(item)]
    return [p for p in paths if p.is_relative_to(ROOT / "src") or p.is_relative_to(ROOT / "workflow")]


def header(path: Path) -> str:
    """A Python file's docstring, or the leading comment of a Snakemake file."""
    source = path.read_text()
    if path.suffix == ".py":
        return ast.get_docstring(ast.parse(source)) or ""
    return "\n".join(line for line in source.splitlines() if line.startswith("#"))[:2000]


def test_the_readings_are_numbered_in_order():
    numbers = list(readings())
    assert numbers == list(range(1, len(numbers) + 1))
    assert len(numbers) >= 31


def test_the_parser_finds_the_links_of_an_item():
    # arrange: an item as §17 writes it
    item = "3. **A reading.** Taken here ([impl/bed_contact.py](../src/saltation/impl/bed_contact.py)), see [§8](#8)."
    # act
    files = code_files(item)
    # assert: the code file, not the anchor
    assert files == [ROOT / "src" / "saltation" / "impl" / "bed_contact.py"]


def test_every_reading_names_a_file_of_the_code_that_exists():
    missing = {n: item.split("**")[1] for n, item in readings().items() if not code_files(item)}
    assert not missing, f"readings of docs/model.md §17 that name no file under src/ or workflow/: {missing}"
    absent = {n: [str(p) for p in code_files(item) if not p.is_file()] for n, item in readings().items()}
    assert not any(absent.values()), absent


def test_every_file_a_reading_names_names_the_section_back():
    files = sorted({p for item in readings().values() for p in code_files(item)})
    silent = {str(p.relative_to(ROOT)) for p in files if "docs/model.md §17" not in " ".join(header(p).split())}
    assert not silent, f"files named by docs/model.md §17 whose docstring does not name it: {silent}"
