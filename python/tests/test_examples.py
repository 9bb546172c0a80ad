"""The Fig. 2 example: draws a PNG with matplotlib, says so and exits 0 without it."""

import subprocess
import sys

import pytest

from conftest import ROOT

EXAMPLE = ROOT / "python" / "examples" / "paper_figure.py"


def test_paper_figure_draws_fig2(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "fig2.png"
    p = subprocess.run([sys.executable, str(EXAMPLE), "--t-end", "30", "--out", str(out)],
                       capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, p.stderr
    assert "robust-afl" in p.stdout and out.stat().st_size > 10_000


def test_paper_figure_without_matplotlib_exits_0(tmp_path):
    # A None entry in sys.modules makes `import matplotlib` raise ImportError.
    code = (
        "import sys, runpy; sys.modules['matplotlib'] = None; "
        f"sys.argv = ['paper_figure.py', '--t-end', '25', '--out', {str(tmp_path / 'f.png')!r}]; "
        f"runpy.run_path({str(EXAMPLE)!r}, run_name='__main__')"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "matplotlib is not installed" in p.stdout
    assert not (tmp_path / "f.png").exists()
