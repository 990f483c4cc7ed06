"""Every notebook in notebooks/ (jupytext py:percent) executes top to bottom.

The notebooks read ``VBICTL_QUICK=1`` (set here) to shrink their grids and sample
counts so the suite stays fast; run them without it for the full studies.
"""

from pathlib import Path

import pytest

# Notebooks whose outputs a dedicated test checks (and so executes) already.
TESTED_ELSEWHERE = {"bode_psd_explorer"}  # tests/test_frequency_vbi.py
NOTEBOOKS = sorted(p for p in (Path(__file__).resolve().parents[1] / "notebooks").glob("*.py")
                   if p.stem not in TESTED_ELSEWHERE)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes(path, tmp_path, monkeypatch):
    jupytext = pytest.importorskip("jupytext")
    nbclient = pytest.importorskip("nbclient")
    monkeypatch.setenv("VBICTL_QUICK", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = jupytext.read(path)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    try:
        client.execute()  # raises CellExecutionError with the failing cell's traceback
    except nbclient.exceptions.CellExecutionError as exc:
        # as the shared_data fixture: a notebook of the reference profiles skips only when
        # they can be had from nowhere (no ../shared/data, $VBICTL_DATA, cache or network)
        if exc.ename == "DatasetUnavailable":
            pytest.skip(f"reference data cannot be had: {exc.evalue}")
        raise
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors


def test_a_newcomer_can_open_them():
    """The README and the gallery say the same two things: the extra to install, and how
    to open a py:percent notebook; the extra holds what those need."""
    import tomllib

    root = Path(__file__).resolve().parents[1]
    extra = tomllib.loads((root / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]["notebooks"]
    assert {r.split(">")[0] for r in extra} >= {"jupyterlab", "jupytext", "ipykernel"}
    for page in (root / "README.md", root / "docs" / "examples" / "index.md"):
        text = page.read_text(encoding="utf-8")
        assert 'python -m pip install -e ".[notebooks]"' in text, page
        assert "jupyter lab notebooks/" in text and "jupytext --to notebook notebooks/" in text
