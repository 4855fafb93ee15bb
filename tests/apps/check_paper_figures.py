#!/usr/bin/env python3
"""Runs scripts/paper-figures into a scratch directory with the given binaries
and checks that it exits 0, writes every figure the docs show, that each SVG
is well-formed XML with an <svg> root, and that numbers.txt has the Fig. 9 and
Fig. 11 sections (the Fig. 11 run fault-free).
usage: check_paper_figures.py SOURCE_DIR STIFFRT_ANALYZE STIFFRT OUT_DIR"""
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

src, analyze, runtime, out = sys.argv[1:5]
shutil.rmtree(out, ignore_errors=True)
env = dict(os.environ, STIFFRT_ANALYZE=analyze, STIFFRT=runtime, PAPER_FIGURES_OUT=out)
r = subprocess.run([os.path.join(src, "scripts", "paper-figures")], cwd=src, env=env, capture_output=True, text=True,
                   timeout=900)
if r.returncode != 0:
    sys.exit("paper-figures exited %d:\n%s" % (r.returncode, r.stderr[-4000:]))
expected = ["fig2_sweep_AB.svg", "fig34_region_A.svg", "fig34_region_B.svg", "fig67_optimize_A.svg",
            "fig67_optimize_D.svg", "fig9_coman_like_sfr.svg", "fig11_sfp_trajectory.svg", "map_iiwa14.svg"]
bad = []
for name in expected:
    path = os.path.join(out, name)
    if not os.path.exists(path):
        bad.append(name + ": not written")
        continue
    try:
        root = ET.parse(path).getroot()
        if not root.tag.endswith("svg"):
            bad.append(name + ": root element is <%s>, not <svg>" % root.tag)
    except ET.ParseError as e:
        bad.append(name + ": not well-formed XML: %s" % e)
numbers = open(os.path.join(out, "numbers.txt")).read()
for section in ("## Fig. 9", "## Fig. 11", "projected SFP extent along d", "run: faults 0, final mode active",
                "## Capability map", "most force after the optimisation"):
    if section not in numbers:
        bad.append("numbers.txt: no '%s'" % section)
if bad:
    sys.exit("\n".join(bad))
print("paper-figures: %d well-formed SVGs" % len(expected))
