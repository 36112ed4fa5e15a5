//! The paper's units (kgf, cm) in SI. Converted once, here, and nowhere else.

/// Standard gravity, m/s^2; also the N per kgf.
pub const G: f64 = 9.806_65;
/// One kilogram-force in newtons.
pub const KGF: f64 = G;
/// One kgf/cm^2 in pascals (the paper's pressure unit).
pub const KGF_PER_CM2: f64 = 98_066.5;
/// One centimetre in metres.
pub const CM: f64 = 0.01;
/// One square centimetre in m^2.
pub const CM2: f64 = 1e-4;
/// One cubic centimetre in m^3.
pub const CM3: f64 = 1e-6;
