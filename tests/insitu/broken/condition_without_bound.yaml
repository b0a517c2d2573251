# expect: needs 'above' or 'below'
# at: 7:26
scenes:
  - name: a
    isosurfaces: [{level: 1}]
    views: [{name: v}]
    trigger: {condition: {field: d, statistic: max}}
