# expect: may not hold '/'
# at: 3:16
output: {name: a/b}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
