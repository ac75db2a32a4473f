camera: {width: 18446744073709551616, height: 48}
