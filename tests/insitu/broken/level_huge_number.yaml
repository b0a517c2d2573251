# expect: expected a number, got '1e999'
# at: 5:27
scenes:
  - name: a
    isosurfaces: [{level: 1e999}]
    views: [{name: v}]
