#pragma once
// The slip-surface iso-values, shared by the case schema (case.slip_threshold's default) and the
// extraction (analysis/slip/extract.cpp, for runs whose run.json predates the key). Measured and
// justified in cases/README.md ("Slip surfaces").

namespace gransph::reference {

// Accumulated plastic strain at which a band counts as plastic: 0.05, 25 × the elastic shear
// strain at yield at the base of the shipped columns (~2·10⁻³, 3α_φ ρ g H / G). Measured on
// column_collapse_bui2008 and inclined_collapse (cases/README.md, "Slip surfaces"): the strain's
// distribution is two modes, the elastic material below 0.005 and the band from 0.05 to > 1,
// with 6–9 % of the particles between them once the band has formed; at the onset the diffuse
// yielding ahead of the band sits at 0.02–0.05 (half the inclined column at t = 0.04 s).
inline constexpr double default_slip_threshold = 0.05;

// The dead zone's boundary: the material that moved less than this fraction of the column's
// initial height (the validation report's "moved < 5 % H", tens of times the elastic settlement
// ρ g H² / 2E ≈ 0.15 mm of the shipped columns).
inline constexpr double dead_zone_fraction = 0.05;

}  // namespace gransph::reference
