name: hostile
grid:
  pieces: [1]
  seeds: [1.5]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
