name: hostile
grid:
  pieces: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]
  seeds: 0..1000000
planners: [tamp-htn]
encodings: [htn]
timeout: 10
