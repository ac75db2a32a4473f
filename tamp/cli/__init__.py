"""The ``tamp`` command line: the only package that imports argparse.

``main`` is the console script; ``common`` holds the exit codes, the error wrapper and
the shared options; one module per group of commands adds its parsers.
"""

from tamp.cli.main import main

__all__ = ["main"]
