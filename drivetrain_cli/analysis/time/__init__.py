"""Time-domain simulation of the nonlinear driveline: backlash, staged springs, drag."""
