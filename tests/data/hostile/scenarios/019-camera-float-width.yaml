camera: {width: 64.5, height: 48}
