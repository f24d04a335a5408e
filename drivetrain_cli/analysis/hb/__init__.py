"""Harmonic balance with alternating frequency-time evaluation, arc-length continuation and
Floquet stability (monodromy), for the driveline's nonlinear couplings (issue 22)."""
