name: [1, 2]
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
