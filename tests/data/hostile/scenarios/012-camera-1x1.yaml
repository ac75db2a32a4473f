camera: {width: 1, height: 1}
