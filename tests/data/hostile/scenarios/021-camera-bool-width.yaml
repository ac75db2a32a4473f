camera: {width: true, height: 48}
