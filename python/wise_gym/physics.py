"""The physics building blocks of the Rust core as plain functions, for analysis and tests.

- ``savitsky(speed, trim_deg, lam, beam, deadrise_deg, rho_w=1025.0, g=9.81, nu=1.19e-6)``:
  Savitsky's (1964) prismatic vee planing surface. Returns a dict with ``lift`` (N, dynamic plus
  buoyant), ``lift_dynamic``, ``lift_buoyant``, ``pressure_drag`` (L tan tau, N), ``friction_drag`` (N),
  ``drag`` (N), ``cp_from_step`` (m forward of the transom), ``c_l0``, ``c_lbeta``, ``cv``,
  ``bottom_speed`` (m/s), ``cf``. Inputs are clamped to Savitsky's validity box
  (0.6 <= C_v <= 13, 2 <= tau <= 15 deg, lambda <= 4, beta <= 30 deg).
- ``schoenherr_cf(re)``: Schoenherr's friction line 0.242/sqrt(C_f) = log10(Re C_f), for a float or an
  array (Re below 1e5 is taken as 1e5).
- ``ground_effect(h_over_b, h_over_c, ram_lift_max_factor=1.8)``: ``induced_drag_factor`` phi(h/b)
  (Wieselsberger, continued smoothly to 1 at h/b = 0.5) and ``ram_lift_factor`` K(h/c).
- ``buoyancy(craft, height, pitch, rho_w=1025.0, g=9.81)``: the hull's hydrostatics at CG height
  ``height`` (m) and pitch ``pitch`` (rad) by section integration: ``force`` (N), centre ``x``, ``z``
  (m, body axes, forward and down of the CG), ``volume`` (m^3), ``waterplane`` and ``wetted_area`` (m^2).
"""

from __future__ import annotations

from ._core import buoyancy, ground_effect, savitsky, schoenherr_cf

__all__ = ["buoyancy", "ground_effect", "savitsky", "schoenherr_cf"]
