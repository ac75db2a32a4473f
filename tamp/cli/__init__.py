"""The ``tamp`` command line: the only package that imports argparse.

``main`` is the console script; ``common`` holds the exit codes, the error wrapper and
the shared options; one module per group of commands adds its parsers. While the CLI's
modules import in the ``tamp`` program, a Ctrl-C or SIGTERM exits at once with 130 or 143
and one line (nothing has started yet); from the first line of ``main`` it unwinds the
command instead (``tamp.cli.signals``).
"""

import contextlib

from tamp.cli.signals import exit_at_once, is_the_program

with exit_at_once() if is_the_program() else contextlib.nullcontext():
    from tamp.cli.main import main

__all__ = ["main"]
