grid:
	pieces: [1]
