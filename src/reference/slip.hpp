#pragma once
// The slip-surface iso-values, shared by the case schema (case.slip_threshold's default) and the
// extraction (render/src/slip_run.cpp, for runs whose run.json predates the key). Measured and
// justified in cases/README.md ("Slip surfaces").

namespace gransph::reference {

// Accumulated plastic strain at which a band counts as plastic: 0.05. The elastic shear strain
// at yield at the base of the shipped columns is ~2·10⁻³ (α_φ ρ g H / G), and the particles that
// only crept through yield at the free surfaces stay below ~0.02 at the onset, while the
// failure band carries 0.1–1 (cases/README.md).
inline constexpr double default_slip_threshold = 0.05;

// The dead zone's boundary: the material that moved less than this fraction of the column's
// initial height (the validation report's "moved < 5 % H", tens of times the elastic settlement
// ρ g H² / 2E ≈ 0.15 mm of the shipped columns).
inline constexpr double dead_zone_fraction = 0.05;

}  // namespace gransph::reference
