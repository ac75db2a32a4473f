"""Worlds the executive acts in: ``base`` (the World protocol) and ``abstract`` (a sampled
world, cheap enough for Monte Carlo evaluation); a Drake world comes next."""
