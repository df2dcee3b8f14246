"""Measures of transfer: rho and tau (paper Table 1), task similarity (Algorithm 2), four-room."""
