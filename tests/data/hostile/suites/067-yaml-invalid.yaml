grid: [unclosed
