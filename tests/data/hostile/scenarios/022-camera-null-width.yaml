camera: {width: null, height: 48}
