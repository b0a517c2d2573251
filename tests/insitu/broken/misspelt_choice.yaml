# expect: did you mean 'fixed'?
# at: 7:25
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    options: {stepping: fxied}
