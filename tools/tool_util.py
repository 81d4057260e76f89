"""What the Python tools share: one-line input errors with exit status 2, and atomic table output."""

import argparse
import os
import sys


TRC_LUMINANCE = (0.212671, 0.715160, 0.072169)  # trc's luminance weights (core/util/math.h)


class InputError(Exception):
    """Bad input: the tool prints one error line naming the file or option and exits with status 2."""


class Parser(argparse.ArgumentParser):
    """argparse with one error line and exit status 2."""

    def error(self, message):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(2)


def write_table(out_dir, lines):
    """Writes the markdown table `lines` to out_dir/table.md atomically, prints it, returns its text."""
    text = "\n".join(lines) + "\n"
    os.makedirs(out_dir, exist_ok=True)
    tmp = os.path.join(out_dir, "table.md.tmp")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, os.path.join(out_dir, "table.md"))
    print(text, end="")
    return text
