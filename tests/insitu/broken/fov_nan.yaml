# expect: expected a finite number, got .nan
# at: 6:28
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, fov: .nan}]
