tracking:
	gate_chi2: 9
