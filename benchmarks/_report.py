"""What the benchmark scripts print: plain-text tables and the machine's processor (the scripts
run from the repository root; this folder is on their import path as their own directory)."""
import platform
import sys


def print_table(title, header, rows, note=None):
    """Print ``rows`` (sequences of values) under ``header``, right-aligned, with ``note`` (a line
    or a list of lines) below."""
    widths = [max(len(str(h)), *(len(str(r[c])) for r in rows)) for c, h in enumerate(header)]
    line = "  ".join(f"{h:>{w}}" for h, w in zip(header, widths))
    print()
    print(title)
    print("-" * len(line))
    print(line)
    print("-" * len(line))
    for r in rows:
        print("  ".join(f"{str(x):>{w}}" for x, w in zip(r, widths)))
    print("-" * len(line))
    if note:
        for text in note if isinstance(note, (list, tuple)) else [note]:
            print(text)
    sys.stdout.flush()


def cpu_model():
    """The processor's model name from /proc/cpuinfo (Linux), else what platform reports."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "?"
