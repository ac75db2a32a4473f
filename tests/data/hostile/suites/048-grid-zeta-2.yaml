name: hostile
grid:
  pieces: [1]
  seeds: [1]
  zeta: 2
planners: [tamp-htn]
encodings: [htn]
timeout: 10
