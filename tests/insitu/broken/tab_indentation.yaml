# expect: tab in indentation
# at: 4:1
scenes:
	- name: a
