// Empirical dynamic-angle correlations for an advancing line (docs/model.md), in the
// normalised form x = (cos theta_s - cos theta_d) / (1 + cos theta_s):
//   Jiang, Oh & Slattery (1979), J. Colloid Interface Sci. 69:74:
//     x = tanh(4.96 Ca^0.702)
//   Bracke, De Voeght & Joos (1989), Progr. Colloid Polym. Sci. 79:142:
//     x = 2 Ca^0.5
//   Seebergh & Berg (1992), Chem. Eng. Sci. 47:4455:
//     x = 2.24 Ca^0.54 (Ca > 1e-3), x = 4.47 Ca^0.42 (Ca < 1e-3); the branches
//     do not meet at 1e-3 (2.24e-3^0.54 = 0.0537, 4.47e-3^0.42 = 0.246): both
//     are given, each used on its own side.
// and the hydrodynamic Cox-Voinov law, theta_d^3 = theta_s^3 + 9 Ca ln(L/Ls)
// (radians), with ln(L/Ls) a parameter.
// Every function returns theta_d in degrees, NaN where the correlation gives
// no angle in [0, 180] deg.
#pragma once

namespace dca::calibration {

double theta_from_x(double x, double theta_s_deg);  // inverts the normalised form
double jiang_1979(double ca, double theta_s_deg);
double bracke_1989(double ca, double theta_s_deg);
double seebergh_berg_1992(double ca, double theta_s_deg);
double cox_voinov(double ca, double theta_s_deg, double ln_L_over_Ls);

}  // namespace dca::calibration
