name: hostile
grid:
  pieces: [1]
  seeds: 1..2
planners: [tamp-htn]
encodings: [htn]
timeout: 10
