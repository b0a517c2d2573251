# expect: expected 3 numbers, got 2
# at: 5:22
scenes:
  - name: a
    slices: [{point: [1, 2]}]
    views: [{name: v}]
