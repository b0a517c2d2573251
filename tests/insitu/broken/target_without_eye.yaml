# expect: needs an 'eye'
# at: 6:31
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, target: [0, 0, 0]}]
