# expect: expected a finite number, got .inf
# at: 6:33
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, distance: .inf}]
