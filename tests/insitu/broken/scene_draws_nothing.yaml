# expect: draws nothing
# at: 4:5
scenes:
  - name: a
    views: [{name: v}]
