camera: {width: 2049, height: 48}
