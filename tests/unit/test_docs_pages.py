"""The pages of docs/: their examples run as written, and their generated sessions are current.

Every Markdown page of ``docs/`` whose examples are ``>>>`` lines is a doctest,
run from the project root (the examples read files of ``examples/``).  Every
command-line session of :data:`biqs.paper.readme.SESSIONS` (the README's quick
start, the study page's ``biqs study show``) is run again and must print what
its page shows; ``python -m biqs.paper.readme --sessions`` rewrites them.
"""

import contextlib
import doctest
import io
import os
from pathlib import Path

import pytest

from biqs.cli import main
from biqs.paper.readme import SESSIONS, Command, Session, render_session, update

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def doctest_pages() -> list[Path]:
    """The Markdown pages of docs/ with ``>>>`` examples."""
    return sorted(path for path in DOCS.rglob("*.md") if "_build" not in path.parts
                  and ">>> " in path.read_text(encoding="utf-8"))


def test_the_user_guide_pages_have_examples():
    names = {path.relative_to(DOCS).as_posix() for path in doctest_pages()}
    assert {"getting-started.md", "guide/impulse-and-loads.md", "guide/frequency-response.md",
            "guide/nonlinear-dynamics.md", "guide/studies.md",
            "guide/optimisation-and-uncertainty.md", "guide/concepts.md"} <= names


def test_the_concepts_page_introduces_each_concept_once():
    """Each concept of the catalogue is introduced by one ``{class}`` reference on its page."""
    import re

    from biqs.models.concepts import CONCEPTS

    text = (DOCS / "guide" / "concepts.md").read_text(encoding="utf-8")
    for cls in CONCEPTS.values():
        found = re.findall(r"\{class\}`biqs\.(?:models\.)?" + cls.__name__ + "`", text)
        assert len(found) == 1, (cls.__name__, found)


@pytest.mark.parametrize("page", doctest_pages(), ids=lambda p: p.relative_to(DOCS).as_posix())
def test_the_examples_of_a_page_run_as_written(page, monkeypatch):
    monkeypatch.chdir(ROOT)
    failures, tried = doctest.testfile(str(page), module_relative=False,
                                       optionflags=doctest.NORMALIZE_WHITESPACE)
    assert tried >= 3 and failures == 0


def run_here(args: tuple[str, ...], folder: Path) -> str:
    """What ``biqs ARGS`` prints, run in this process (the imports are paid once).

    The same output as ``python -m biqs ARGS``, the sessions' own runner, which
    the probe below runs as it is.
    """
    out = io.StringIO()
    cwd = Path.cwd()
    os.chdir(folder)
    try:
        with contextlib.redirect_stdout(out):
            code = main(list(args))
    finally:
        os.chdir(cwd)
    assert code == 0, f"`biqs {' '.join(args)}` exited with {code}"
    return out.getvalue()


@pytest.mark.parametrize("session", SESSIONS, ids=lambda s: s.name)
def test_a_session_shows_what_its_commands_print_now(session):
    page = ROOT / session.page
    text = page.read_text(encoding="utf-8")
    fresh = render_session(session, ROOT / "examples", run=run_here)
    assert update(text, {session.marker: fresh}) == text, (
        f"{session.page}: the output of {session.name!r} is stale; "
        "`python -m biqs.paper.readme --sessions` rewrites it")


def test_a_session_shows_commands_and_their_output_but_hides_times(tmp_path):
    (tmp_path / "examples").mkdir()
    session = Session("probe", "x.md", (Command(("info", "--n", "3")),
                                        Command(("--version",), note="its version")))
    block = render_session(session, tmp_path / "examples").splitlines()   # python -m biqs
    assert block[0] == "```console" and block[-1] == "```"
    assert block[1] == "$ biqs info --n 3" and "Omega2 = 4.76095" in "\n".join(block)
    assert block[-2] == "$ biqs --version   # its version"
    assert block == render_session(session, tmp_path / "examples", run=run_here).splitlines()


def test_a_failing_session_command_is_an_error(tmp_path):
    (tmp_path / "examples").mkdir()
    with pytest.raises(Exception, match="no-such-flag"):
        render_session(Session("bad", "x.md", (Command(("info", "--no-such-flag")),)),
                       tmp_path / "examples")
