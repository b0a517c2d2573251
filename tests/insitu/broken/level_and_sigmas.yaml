# expect: give exactly one of 'level'
# at: 5:19
scenes:
  - name: a
    isosurfaces: [{level: 1, sigmas: 4}]
    views: [{name: v}]
