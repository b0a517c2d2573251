# expect: unknown key (11 keys are allowed here
# at: 7:5
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    wobble: 3
