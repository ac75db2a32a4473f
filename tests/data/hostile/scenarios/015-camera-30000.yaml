camera: {width: 30000, height: 30000}
