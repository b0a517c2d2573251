# expect: extinction must not be negative
# at: 7:20
scenes:
  - name: a
    volume:
      range: [0, 1]
      extinction: [[0.5, -1]]
    views: [{name: v}]
