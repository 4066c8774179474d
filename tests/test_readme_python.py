"""The README's Python example runs as written, in an empty folder."""

from __future__ import annotations

from pathlib import Path

README = Path(__file__).parent.parent / "README.md"


def python_example() -> str:
    text = README.read_text(encoding="utf-8")
    start = text.index("```python", text.index("From Python:")) + len("```python")
    return text[start : text.index("```", start)]


def test_the_readme_python_example_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = python_example()
    assert "sabotsep.sweep(" in code and "sabotsep.montecarlo(" in code
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102
    assert (tmp_path / "runs/009-original/summary.json").is_file()
    assert len(namespace["mc"].table) == 50 and len(namespace["sweep"].table) == 5
