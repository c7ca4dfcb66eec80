loopdyn: 1
name: x
frames:
	- {id: 1}
