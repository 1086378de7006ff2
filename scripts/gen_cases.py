#!/usr/bin/env python3
"""Write golden/cases/*.json: runs the case generator, the package scripts/cases/ (its usage:
scripts/cases/__main__.py), as `python3 -m cases` from scripts/ would."""

import runpy

runpy.run_module("cases", run_name="__main__", alter_sys=True)
