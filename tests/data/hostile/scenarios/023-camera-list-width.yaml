camera: {width: [640], height: 48}
