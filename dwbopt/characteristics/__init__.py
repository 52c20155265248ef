"""Every kinematic characteristic: the catalogue of quantities and their CasADi expressions."""
