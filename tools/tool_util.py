"""What the Python tools share: one-line input errors with exit status 2, and atomic file and table output."""

import argparse
import os
import subprocess
import sys
import tempfile


TRC_LUMINANCE = (0.212671, 0.715160, 0.072169)  # trc's luminance weights (core/util/math.h)


class InputError(Exception):
    """Bad input: the tool prints one error line naming the file or option and exits with status 2."""


class Parser(argparse.ArgumentParser):
    """argparse with one error line and exit status 2."""

    def error(self, message):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        sys.exit(2)


def write_atomic(path, text):
    """Writes text to path through a temporary file in its folder and a rename: readers see the old file or the
    new one, whole, and a failure leaves no partial file."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)  # mkstemp's 0600 otherwise
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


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


def machine():
    """lscpu's model name and the widest vector ISA its flags name."""
    model, flags = "unknown CPU", ""
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                model = line.split(":", 1)[1].strip()
            elif line.startswith("Flags:"):
                flags = " " + line.split(":", 1)[1] + " "
    except OSError:
        pass
    isa = next((n for f, n in [("avx512f", "AVX-512"), ("avx2", "AVX2"), ("avx", "AVX"), ("sse4_2", "SSE4.2"), ("asimd", "NEON")]
                if f" {f} " in flags), "unknown ISA")
    return f"{model}, {isa}, {os.cpu_count()} cores"
