# expect: expected a sequence
# at: 3:9
scenes: "abc
