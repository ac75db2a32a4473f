"""tamp: task and motion planning in belief space for a two-arm shape sorter."""

__version__ = "0.1.0"
