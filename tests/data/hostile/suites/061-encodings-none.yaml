name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [classical]
timeout: 10
