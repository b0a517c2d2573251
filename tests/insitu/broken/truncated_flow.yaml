# expect: YAML syntax
# at: 3:1
scenes: [{name: a, views: [{name: v