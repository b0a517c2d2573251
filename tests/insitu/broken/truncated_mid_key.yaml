# expect: scenes[0].vi: unknown key
# at: 6:5
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    vi