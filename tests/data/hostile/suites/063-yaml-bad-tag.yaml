name: hostile
grid:
  pieces: [1]
  seeds: [1]
planners: [tamp-htn]
encodings: [htn]
timeout: 10
description: !!binary 'AAAA'
