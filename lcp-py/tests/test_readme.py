"""The README's Python example runs, and prints what the README says it prints.

The code is taken from the README itself (the first ```python block of the
section "Quick start: Python", and the ```text block after it),
so the documentation cannot drift from the module."""

import contextlib
import io
import re

from conftest import REPO


def blocks_after(text, heading):
    start = text.index(heading)
    section = text[start:]
    code = re.search(r"```python\n(.*?)```", section, re.S)
    assert code, f"no ```python block after {heading!r}"
    shown = re.search(r"```text\n(.*?)```", section[code.end():], re.S)
    return code.group(1), shown.group(1) if shown else None


def run(code):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "<README example>", "exec"), {"__name__": "__readme__"})
    return out.getvalue()


def test_the_readme_example_prints_what_the_readme_shows():
    text = (REPO / "README.md").read_text()
    code, shown = blocks_after(text, "## Quick start: Python")
    assert len(code.strip().splitlines()) <= 6, code
    assert shown is not None, "the README shows no output of the example"
    assert run(code) == shown


def test_the_package_readme_example_runs():
    text = (REPO / "lcp-py" / "README.md").read_text()
    code, _ = blocks_after(text, "# lcpsolve")
    printed = run(code)
    assert printed.startswith("solved "), printed
