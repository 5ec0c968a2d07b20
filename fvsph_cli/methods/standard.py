"""Traditional SPH: the h_ij kernel everywhere, grad-h terms neglected (f = 1).

drho_i/dt = sum_j m_j v_ij . grad W(r_ij, h_ij); dv_i/dt = -sum_j m_j (P_i + P_j + Pi_ij)
grad W(h_ij), P = p/rho^2; du_i/dt = P_i drho_i/dt + viscous work + heat (methods/pairs.py).
"""

from fvsph_cli.methods import pairs
from fvsph_cli.methods.base import ITERATION_NONE, Method


class Standard(Method):
    name = "standard"
    curvilinear = True  # the pair terms on eta, the hoop terms after (docs/axisymmetric.md)

    def rates(self, dim: int, n: int, arrays: dict, nbr) -> dict:
        pairs.fill_value(arrays["f"].shape[0], arrays["f"], 1.0)
        pairs.continuity(False, dim, n, arrays, nbr)
        pairs.copy_values(n, arrays["d0"], arrays["drho"])
        pairs.forces(pairs.MEAN_H, dim, n, arrays, nbr, self.coefficients)
        return dict(ITERATION_NONE)
