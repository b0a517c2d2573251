# expect: viridis
# at: 5:43
scenes:
  - name: a
    slices: [{point: [0, 0, 0], colormap: rainbow}]
    views: [{name: v}]
