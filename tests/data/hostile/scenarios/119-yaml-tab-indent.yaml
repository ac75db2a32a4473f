camera:
	width: 64
