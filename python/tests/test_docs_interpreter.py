# The docs run Python with Debian's interpreter (issue 24 item 12): the module
# is built for, and the Debian package installs it for, /usr/bin/python3; a
# bare `python3` finds pyenv's or a venv's first, without the module or numpy.
# Every command in README.md and docs/*.md that starts an interpreter (a
# `python3` followed by an argument) names /usr/bin/python3.
import os
import pathlib
import re

SOURCE_DIR = pathlib.Path(os.environ.get("STIFFRT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))

# `python3` as a command: at the start, after a space, a backtick, `(`, `|`,
# `;`, `&` or an environment assignment's value, and followed by an argument.
COMMAND = re.compile(r"(?:^|(?<=[\s`(|;&]))(?P<path>[\w./~-]*/)?python3 (?=\S)")


def bare_python_commands(text):
    for number, line in enumerate(text.splitlines(), 1):
        for m in COMMAND.finditer(line):
            if m.group("path") != "/usr/bin/":
                yield number, line.strip()


def test_the_rule_finds_a_bare_interpreter():
    assert list(bare_python_commands('PYTHONPATH=x python3 -c "import stiffrt"'))
    assert list(bare_python_commands("    python3 examples/python/feasibility.py"))
    assert list(bare_python_commands("`~/.pyenv/shims/python3 -m pytest`"))
    assert not list(bare_python_commands('PYTHONPATH=x /usr/bin/python3 -c "import stiffrt"'))
    assert not list(bare_python_commands("Debian's `python3` imports it; apt install python3-numpy"))


def test_docs_name_debians_interpreter():
    pages = [SOURCE_DIR / "README.md", *sorted((SOURCE_DIR / "docs").glob("*.md"))]
    found = [f"{page.relative_to(SOURCE_DIR)}:{n}: {line}"
             for page in pages for n, line in bare_python_commands(page.read_text())]
    assert not found, "a bare python3 (use /usr/bin/python3):\n" + "\n".join(found)
