"""Allow ``python -m tamp``."""

from tamp.cli import main

raise SystemExit(main())
