camera: {width: 0, height: 48}
