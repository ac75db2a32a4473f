name: hostile
grid:
  pieces: [1]
  seeds: 0..100000000
planners: [tamp-htn]
encodings: [htn]
timeout: 10
