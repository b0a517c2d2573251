# expect: expected a finite number, got -.inf
# at: 5:27
scenes:
  - name: a
    isosurfaces: [{level: -.inf}]
    views: [{name: v}]
