pieces: [cross]
