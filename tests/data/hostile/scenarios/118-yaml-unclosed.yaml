pieces: [{shape: cross
