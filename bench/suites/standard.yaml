# The standard comparison: 1 to 10 pieces drawn from all four colours (so each
# instance mixes colours), five seeds each, default belief parameters.
#   tamp compare bench/suites/standard.yaml --jobs 2 -o bench/results/standard
# (or `make bench`, which runs bench/compare.py: the same, with --force)
name: standard
description: 1 to 10 pieces of mixed colours, 5 seeds, default parameters
grid:
  pieces: 1..10
  colours: [all]
  noise: [0.05]
  zeta: [0.5]
  b_min: [0.5]
  rho: [1.0]
  feedback_guess: [ml]
  seeds: 1..5
planners: [fast-downward, fast-downward-opt, symk, enhsp, tamp-htn, pyperplan]
encodings: [classical, htn]
timeout: 60
# 8 GB of address space per run: ENHSP's JVM reserves far more than it uses, and
# under 4 GB it fails to allocate from 4 pieces on (the planners in C++ stay far below).
memory_mb: 8192
