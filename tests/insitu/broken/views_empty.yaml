# expect: needs at least one view
# at: 6:12
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: []
