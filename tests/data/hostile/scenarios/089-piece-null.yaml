pieces: [null]
