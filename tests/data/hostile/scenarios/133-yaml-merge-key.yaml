base: &b {width: 64}
camera: {<<: *b, height: 48}
