#!/usr/bin/env python3
"""Every executable and subcommand answers --help with exit 0, and its help
and its man page say every flag and every exit code its code has.

usage: check_help_and_man.py SOURCE_DIR NAME=EXE [NAME=EXE ...]

For each tool, the flags are the "--name" string literals of its source files
(the flag tables and parsers), the exit codes the numbers of its kExit*
constants and of its `return N;` statements in the files that parse the
command line. Each flag must appear in `TOOL --help` or one of its
subcommands' `--help`, and in cmake/packaging/man/TOOL.1; the exit codes
listed by the help ("exit codes: ...") and by the man page's EXIT STATUS must
both be the code's. Prints every mismatch; exit 1 if any.
"""
import pathlib
import re
import subprocess
import sys

# tool -> (source globs relative to SOURCE_DIR, subcommands, files whose returns are exit codes)
TOOLS = {
    "stiffrt": (["firmware_rt/apps/*.cpp", "firmware_rt/apps/*.hpp"], ["run", "replay", "command"],
                ["firmware_rt/apps/flags.hpp", "firmware_rt/apps/cmd_replay.cpp"]),
    "stiffrt-analyze": (["core/apps/*.cpp", "core/apps/cli.hpp", "core/apps/analysis/analysis_setup.cpp"],
                        ["model", "region", "optimize", "sweep", "trajectory", "map"],
                        ["core/apps/cli.hpp", "common/include/stiffrt/common/output_file.hpp"]),
    "stiffrt-can": (["drivers/apps/stiffrt_can.cpp"], ["decode", "budget", "probe"],
                    ["drivers/apps/stiffrt_can.cpp", "common/include/stiffrt/common/output_file.hpp"]),
    "stiffrt-sim": (["sim_bus/apps/stiffrt_sim.cpp"], [], ["sim_bus/apps/stiffrt_sim.cpp"]),
}
FLAG = re.compile(r'"(--[a-z][A-Za-z0-9-]*)')
EXIT_CONST = re.compile(r"kExit\w*\s*=\s*(\d+)")
RETURN = re.compile(r"return\s+(?:[^;?]*\?\s*)?(\d)\s*(?::\s*(\d)\s*)?;")
NOT_FLAGS = {"--"}


def code_facts(root, globs, exit_files):
    flags, codes = set(), set()
    for g in globs:
        for f in sorted(root.glob(g)):
            # Code, not comments (a comment may show a placeholder like "--name value").
            text = "\n".join(line.split("//", 1)[0] for line in f.read_text().splitlines())
            flags |= set(FLAG.findall(text))
    for name in exit_files:
        text = (root / name).read_text()
        codes |= {int(c) for c in EXIT_CONST.findall(text)}
        if not EXIT_CONST.search(text):
            for a, b in RETURN.findall(text):
                codes.add(int(a))
                if b:
                    codes.add(int(b))
    return flags - NOT_FLAGS, codes


def listed_codes(text):
    """Exit codes named by an 'exit code(s): 0 ..., 2 ...' line or an EXIT STATUS section."""
    return {int(c) for c in re.findall(r"(?<![\w.-])(\d{1,3})(?=\s|\)|;|,)", text)}


def man_text(root, tool):
    raw = (root / "cmake/packaging/man" / f"{tool}.1").read_text()
    return raw.replace("\\-", "-").replace("\\fB", "").replace("\\fR", "").replace("\\fI", "")


def main():
    root = pathlib.Path(sys.argv[1])
    exes = dict(a.split("=", 1) for a in sys.argv[2:])
    problems = []
    for tool, (globs, subcommands, exit_files) in TOOLS.items():
        if tool not in exes:
            continue
        flags, codes = code_facts(root, globs, exit_files)
        helps = []
        for args in [["--help"]] + [[s, "--help"] for s in subcommands]:
            p = subprocess.run([exes[tool], *args], capture_output=True, text=True, timeout=60)
            if p.returncode != 0:
                problems.append(f"{tool} {' '.join(args)}: exit {p.returncode}, expected 0 ({p.stderr.strip()[:200]})")
            if not p.stdout.strip():
                problems.append(f"{tool} {' '.join(args)}: prints nothing on standard output")
            helps.append(p.stdout)
        help_all = "\n".join(helps)
        man = man_text(root, tool)
        for flag in sorted(flags):
            if not re.search(re.escape(flag) + r"(?![A-Za-z0-9-])", help_all):
                problems.append(f"{tool}: flag {flag} is in the code but in no --help")
            if not re.search(re.escape(flag) + r"(?![A-Za-z0-9-])", man):
                problems.append(f"{tool}: flag {flag} is in the code but not in {tool}(1)")
        for sub in subcommands:
            if not re.search(r"(?<![\w-])" + re.escape(sub) + r"(?![\w-])", man):
                problems.append(f"{tool}: subcommand {sub} is not in {tool}(1)")
        exit_lines = " ".join(m.group(1) for m in re.finditer(r"exit codes?:([^\n]*)", help_all))
        in_help = listed_codes(exit_lines)
        status = re.search(r"\.SH EXIT STATUS\n(.*?)(?=\n\.SH|\Z)", man, re.S)
        in_man = listed_codes(status.group(1)) if status else set()
        if in_help != codes:
            problems.append(f"{tool}: --help lists exit codes {sorted(in_help)}, the code has {sorted(codes)}")
        if in_man != codes:
            problems.append(f"{tool}: {tool}(1) EXIT STATUS lists {sorted(in_man)}, the code has {sorted(codes)}")
    for p in problems:
        print(p)
    print(f"{len(exes)} tools checked, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
