# expect: duplicate key
# at: 5:5
scenes:
  - name: a
    name: b
    isosurfaces: [{level: 1}]
    views: [{name: v}]
