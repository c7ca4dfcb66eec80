loopdyn: 2
