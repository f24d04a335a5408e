network:
	inertias: []
