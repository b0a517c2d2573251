# expect: two views are called 'v_1'
# at: 6:12
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v, count: 2}, {name: v_1}]
