"""What the report scripts (report.py, grain_report.py, split_report.py, peak_report.py) share:
their command line and the number format of their tables. YADE runs none of it."""

import argparse
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def g3(x):
    """A value in a report: three significant digits, "0" for zero, "-" for none."""
    if x is None:
        return "-"
    if x == 0:
        return "0"
    return "%.3g" % x


def arguments(doc, **paths):
    """A report script's argument parser: described by the first paragraph of its doc, with an
    option --NAME per keyword (underscores written as dashes) whose default is the repository
    path given."""
    ap = argparse.ArgumentParser(description=doc.split("\n\n")[0])
    for name, path in paths.items():
        ap.add_argument("--" + name.replace("_", "-"), default=os.path.join(ROOT, path))
    return ap
