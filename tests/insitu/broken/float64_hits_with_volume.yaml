# expect: scenes[0].options.hit_arithmetic: options.hit_arithmetic: float64 re-solves
# at: 8:31
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    volume: {range: [0, 2], gaussian: {centre: 1, width: 0.1, peak: 1}}
    views: [{name: v}]
    options: {hit_arithmetic: float64}
