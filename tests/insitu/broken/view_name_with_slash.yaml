# expect: is not a plain name
# at: 6:20
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: a/b}]
