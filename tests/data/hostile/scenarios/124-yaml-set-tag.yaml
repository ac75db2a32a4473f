pieces: !!set {a, b}
