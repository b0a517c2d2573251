# expect: expected true or false, got 'maybe'
# at: 7:13
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    cinema: maybe
