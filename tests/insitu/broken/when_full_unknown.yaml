# expect: is not one of wait, drop_oldest
# at: 3:21
output: {when_full: drop}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
