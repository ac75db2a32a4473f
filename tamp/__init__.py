"""tamp: task and motion planning in belief space for a two-arm shape sorter."""

__version__ = "0.1.0"

import warnings as _warnings

# up_lpg imports pkg_resources, which we pin on purpose (pyproject.toml); its
# deprecation warning would otherwise greet every command that touches UP's factory.
_warnings.filterwarnings("ignore", message="pkg_resources is deprecated", category=UserWarning)
