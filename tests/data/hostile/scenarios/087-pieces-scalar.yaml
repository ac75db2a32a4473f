pieces: 10
