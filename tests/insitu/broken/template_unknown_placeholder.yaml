# expect: unknown placeholder {scen}
# at: 3:16
output: {name: "{scen}_{step}"}
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
