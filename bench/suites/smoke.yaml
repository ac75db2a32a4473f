# A tiny suite for the tests and a quick check of an installation (about 10 s).
name: smoke
description: one and two pieces of any colour, two seeds
grid:
  pieces: 1..2
  colours: [all]
  seeds: [1, 2]
planners: [fast-downward, pyperplan]
encodings: [classical, htn]
timeout: 20
memory_mb: 4096
